vtk_module_add_module(IsoKD::ParaView
  CLASSES vtkIsoRayCastRepresentation)
