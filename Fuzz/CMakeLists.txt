# libFuzzer targets (clang only: configure a separate build with CMAKE_CXX_COMPILER=clang++ and
# ISOKD_FUZZ=ON; scripts/sanitize.sh does). Each links Core built with the same sanitizers; with
# VTK configured, the attached-tree target also IsoKD::VtkCore and the raw-volume target the
# tool's file layer (Apps/IO).
set(isokd_fuzz_targets CellIntersection KdTreeStorage CameraRays)
if(ISOKD_HAVE_VTK)
  list(APPEND isokd_fuzz_targets AttachedTree RawVolume)
endif()
foreach(target ${isokd_fuzz_targets})
  add_executable(Fuzz${target} Fuzz${target}.cxx)
  target_link_libraries(Fuzz${target} PRIVATE IsoKD::CoreKernels)
  target_compile_options(Fuzz${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(Fuzz${target} PRIVATE -fsanitize=fuzzer)
endforeach()
if(ISOKD_HAVE_VTK)
  target_link_libraries(FuzzAttachedTree PRIVATE IsoKD::VtkCore VTK::CommonCore VTK::CommonDataModel)
  target_link_libraries(FuzzRawVolume PRIVATE IsoKD::IO)
endif()
