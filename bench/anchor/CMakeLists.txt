# The C++ Embree packet anchor of bench/engine_benchmark.py (Debian's libembree-dev).
find_package(embree 3 QUIET)
if(embree_FOUND)
  add_executable(isokd-embree-anchor EmbreePackets.cxx)
  target_link_libraries(isokd-embree-anchor PRIVATE embree OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
else()
  message(STATUS "Embree 3 not found: no C++ Embree anchor for the benchmark")
endif()
