# IsoKD::Core: every algorithm, plain C++17 with GLM and OpenMP, no VTK.
add_library(IsoKDCore
  src/AnalyticFields.cxx
  src/Camera.cxx
  src/KdTree.cxx
  src/KdTreeStorage.cxx
  src/MacroCellGrid.cxx
  src/Picking.cxx
  src/RayCaster.cxx
  src/SummedAreaTable.cxx
  src/ReferenceIntersector.cxx
  src/Verification.cxx
  src/Volume.cxx)
add_library(IsoKD::Core ALIAS IsoKDCore)
target_include_directories(IsoKDCore PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(IsoKDCore PUBLIC glm::glm OpenMP::OpenMP_CXX)
target_compile_definitions(IsoKDCore PRIVATE GLM_ENABLE_EXPERIMENTAL)
# -Wno-psabi: the AVX2 lane walk (PacketCells.h) passes AVX vectors only inside functions it inlines.
target_compile_options(IsoKDCore PRIVATE -Wall -Wextra -Wno-psabi)
set_target_properties(IsoKDCore PROPERTIES EXPORT_NAME Core)
install(TARGETS IsoKDCore EXPORT IsoKDVTK)
install(DIRECTORY include/isokd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()
