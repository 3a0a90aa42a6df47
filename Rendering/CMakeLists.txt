# IsoKD::Rendering: the vtkVolumeMapper that ray-casts iso-surfaces with IsoKD's Core.
vtk_module_add_module(IsoKD::Rendering
  CLASSES vtkIsoRayCastMapper)
vtk_module_link(IsoKD::Rendering PRIVATE IsoKD::Core)
