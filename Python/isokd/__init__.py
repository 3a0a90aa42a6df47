"""IsoKD for VTK and ParaView Python: CPU iso-surface ray casting with min/max kD-trees.

    import sys; sys.path.insert(0, "<IsoKD build>/lib/python3/dist-packages")
    from isokd import vtkIsoKdTreeFilter, vtkIsoRayCastMapper
"""
from .IsoKDFilters import *  # noqa: F401,F403
from .IsoKDRendering import *  # noqa: F401,F403
