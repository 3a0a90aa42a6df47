# IsoKD::Filters: the VTK filter that builds and caches the kD-tree; the tree travels with the
# image as field data (IsoKD::VtkCore's vtkIsoKdTreeFieldData.h).
vtk_module_add_module(IsoKD::Filters
  CLASSES vtkIsoKdTreeFilter)
vtk_module_link(IsoKD::Filters PUBLIC IsoKD::Core)
