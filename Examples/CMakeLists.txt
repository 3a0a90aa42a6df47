# The C++ pipeline example (the Python one, Examples/render_isosurface.py, runs under pvpython).
add_executable(isokd-vtk-render RenderIsosurface.cxx)
target_link_libraries(isokd-vtk-render PRIVATE IsoKD::Rendering IsoKD::Filters VTK::IOXML VTK::IOImage
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::TestingRendering)
vtk_module_autoinit(TARGETS isokd-vtk-render MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
target_compile_options(isokd-vtk-render PRIVATE -Wall -Wextra)
