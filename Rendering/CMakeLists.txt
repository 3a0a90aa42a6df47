# IsoKD::Rendering: the vtkVolumeMapper that ray-casts iso-surfaces with IsoKD's Core.
vtk_module_add_module(IsoKD::Rendering
  CLASSES vtkIsoRayCastMapper
  SOURCES vtkIsoSceneSettings.cxx
  PRIVATE_HEADERS vtkIsoSceneSettings.h)
vtk_module_link(IsoKD::Rendering PRIVATE IsoKD::Core)
