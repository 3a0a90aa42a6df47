# The ParaView plugin: the filter "IsoKD kD-Tree" and the representation "IsoKD Ray Cast".
paraview_add_plugin(IsoKD
  VERSION "${PROJECT_VERSION}"
  MODULES IsoKD::Filters IsoKD::Rendering IsoKD::ParaView
  SERVER_MANAGER_XML IsoKD.xml)
