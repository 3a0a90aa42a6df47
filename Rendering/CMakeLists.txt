# IsoKD::Rendering: the vtkVolumeMapper that ray-casts iso-surfaces with IsoKD's Core.
vtk_module_add_module(IsoKD::Rendering
  CLASSES vtkIsoPicker vtkIsoRayCastMapper
  SOURCES vtkIsoImageCompositor.cxx vtkIsoSceneSettings.cxx vtkIsoSelectionIds.cxx vtkIsoStructureCache.cxx
  PRIVATE_HEADERS vtkIsoImageCompositor.h vtkIsoSceneSettings.h vtkIsoSelectionIds.h vtkIsoStructureCache.h)
vtk_module_link(IsoKD::Rendering PRIVATE IsoKD::Core)
