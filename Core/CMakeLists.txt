# IsoKD::Core: every algorithm, plain C++17 with GLM and OpenMP, no VTK.
add_library(IsoKDCore
  src/AnalyticFields.cxx
  src/Camera.cxx
  src/CellMaskCache.cxx
  src/KdTree.cxx
  src/KdTreeStorage.cxx
  src/MacroCellGrid.cxx
  src/Picking.cxx
  src/RayPlacement.cxx
  src/RayCaster.cxx
  src/SummedAreaTable.cxx
  src/ReferenceIntersector.cxx
  src/Verification.cxx
  src/Volume.cxx)
add_library(IsoKD::Core ALIAS IsoKDCore)
target_include_directories(IsoKDCore PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The kernels (lanes, packets, cell walks, traversals, cell intersection; src/kernels) are
# Core's own: only the public headers of include/isokd are installed.
target_include_directories(IsoKDCore PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(IsoKDCore PUBLIC glm::glm OpenMP::OpenMP_CXX)
target_compile_definitions(IsoKDCore PRIVATE GLM_ENABLE_EXPERIMENTAL)
# -Wno-psabi: the AVX2 lane walk (PacketCells.h) passes AVX vectors only inside functions it inlines.
target_compile_options(IsoKDCore PRIVATE -Wall -Wextra -Wno-psabi)
set_target_properties(IsoKDCore PROPERTIES EXPORT_NAME Core)
install(TARGETS IsoKDCore EXPORT IsoKDVTK)
install(DIRECTORY include/isokd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# For tests and fuzzers that reach the kernels directly (never installed or exported).
add_library(IsoKDCoreKernels INTERFACE)
add_library(IsoKD::CoreKernels ALIAS IsoKDCoreKernels)
target_include_directories(IsoKDCoreKernels INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(IsoKDCoreKernels INTERFACE IsoKDCore)

if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()
