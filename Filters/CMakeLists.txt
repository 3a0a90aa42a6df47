# IsoKD::Filters: the VTK filter that builds and caches the kD-tree; the tree travels with the
# image as field data (vtkIsoKdTreeFieldData.h, not wrapped: it speaks Core types).
vtk_module_add_module(IsoKD::Filters
  CLASSES vtkIsoKdTreeFilter
  SOURCES vtkIsoKdTreeFieldData.cxx vtkIsoScalarView.cxx
  NOWRAP_HEADERS vtkIsoKdTreeFieldData.h vtkIsoScalarView.h)
vtk_module_link(IsoKD::Filters PUBLIC IsoKD::Core)
