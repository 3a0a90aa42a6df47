"""IsoKD for VTK and ParaView Python: CPU iso-surface ray casting with min/max kD-trees.

    import sys; sys.path.insert(0, "<IsoKD build>/python")
    from isokd import vtkIsoKdTreeFilter
"""
from .IsoKDFilters import *  # noqa: F401,F403
