# IsoKD::VtkCore: what the VTK layers and the command-line tool share to speak to Core (not
# wrapped: it speaks Core types). vtkIsoScalarView.h: point arrays as Core volume views, the VTK
# and Core type maps, the scalar array fallback, the direction matrix; vtkIsoKdTreeFieldData.h:
# the kD-tree as field data. Errors are Core's InvalidInput, caught at the VTK boundary.
vtk_module_add_module(IsoKD::VtkCore
  SOURCES vtkIsoKdTreeFieldData.cxx vtkIsoScalarView.cxx
  HEADERS vtkIsoKdTreeFieldData.h vtkIsoScalarView.h)
vtk_module_link(IsoKD::VtkCore PUBLIC IsoKD::Core)
