# libFuzzer targets (clang only: configure a separate build with CMAKE_CXX_COMPILER=clang++ and
# ISOKD_FUZZ=ON; scripts/sanitize.sh does). Each links Core built with the same sanitizers.
foreach(target CellIntersection KdTreeStorage CameraRays)
  add_executable(Fuzz${target} Fuzz${target}.cxx)
  target_link_libraries(Fuzz${target} PRIVATE IsoKD::Core)
  target_compile_options(Fuzz${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(Fuzz${target} PRIVATE -fsanitize=fuzzer)
endforeach()
