# The C++ pipeline example (the Python one, Examples/render_isosurface.py, runs under pvpython).
# Built inside IsoKD's tree, or on its own against an installed IsoKD, as any project would:
#   cmake -S Examples -B build-example -DCMAKE_PREFIX_PATH=<IsoKD's install prefix>
# (the test install.downstream_cxx does exactly that).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.16)
  project(IsoKDExample C CXX) # C: ParaView's VTK looks for MPI's C interface
  set(CMAKE_CXX_STANDARD 17)
  find_package(IsoKD 0.1 REQUIRED) # brings VTK (or ParaView's VTK) with it
  if(NOT IsoKD_WITH_VTK)
    message(FATAL_ERROR "this IsoKD was built without VTK: no IsoKD::Rendering")
  endif()
  if(NOT IsoKD_WITH_PARAVIEW)
    find_package(VTK REQUIRED COMPONENTS IOXML IOImage RenderingOpenGL2 RenderingVolumeOpenGL2 TestingRendering)
  endif()
endif()
add_executable(isokd-vtk-render RenderIsosurface.cxx)
target_link_libraries(isokd-vtk-render PRIVATE IsoKD::Rendering IsoKD::Filters VTK::IOXML VTK::IOImage
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::TestingRendering)
vtk_module_autoinit(TARGETS isokd-vtk-render MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
target_compile_options(isokd-vtk-render PRIVATE -Wall -Wextra)

# Core alone (no VTK), and every installed Core header compiled on its own: the public headers
# are a closed set (none reaches Core's private kernels, which are not installed).
add_executable(isokd-core-pick CorePick.cxx)
target_link_libraries(isokd-core-pick PRIVATE IsoKD::Core)
get_target_property(isokd_core_includes IsoKD::Core INTERFACE_INCLUDE_DIRECTORIES)
set(isokd_header_checks "")
foreach(dir ${isokd_core_includes})
  if(NOT dir MATCHES "\\$<" AND EXISTS "${dir}/isokd")
    file(GLOB isokd_core_headers "${dir}/isokd/*.h")
    foreach(header ${isokd_core_headers})
      get_filename_component(name ${header} NAME_WE)
      set(check "${CMAKE_CURRENT_BINARY_DIR}/header_checks/${name}.cxx")
      file(WRITE ${check} "#include \"isokd/${name}.h\"\n")
      list(APPEND isokd_header_checks ${check})
    endforeach()
  endif()
endforeach()
if(isokd_header_checks)
  add_library(isokd-core-headers OBJECT ${isokd_header_checks})
  target_link_libraries(isokd-core-headers PRIVATE IsoKD::Core)
endif()

