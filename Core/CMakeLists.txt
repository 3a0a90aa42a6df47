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
  src/Volume.cxx
  # The frame kernel once per instruction set (kernels/KernelIsa.h), last: where the copies of
  # an inline function of the standard library or GLM merge at link time, the first object's
  # wins, and the order narrowest first makes it one that every kernel calling it can run.
  src/FrameKernelSse2.cxx)
if(MSVC)
  message(FATAL_ERROR "IsoKD's kernels use GCC's vector extensions and x86 builtins: build with GCC or clang")
endif()
# The flags of each kernel (also the tests' per-instruction-set files). Results stay
# bit-identical across kernels: no fused multiply-adds (AVX-512 implies FMA).
set(ISOKD_SSE2_FLAGS -ffp-contract=off)
set(ISOKD_AVX2_FLAGS -mavx2 -ffp-contract=off)
set(ISOKD_AVX512_FLAGS -mavx512f -mavx512dq -mavx512bw -mavx512vl -ffp-contract=off)
set(ISOKD_X86 OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(ISOKD_X86 ON)
endif()
set_source_files_properties(src/FrameKernelSse2.cxx PROPERTIES COMPILE_OPTIONS "${ISOKD_SSE2_FLAGS}")
if(ISOKD_X86)
  target_sources(IsoKDCore PRIVATE src/FrameKernelAvx2.cxx src/FrameKernelAvx512.cxx)
  set_source_files_properties(src/FrameKernelAvx2.cxx PROPERTIES COMPILE_OPTIONS "${ISOKD_AVX2_FLAGS}")
  set_source_files_properties(src/FrameKernelAvx512.cxx PROPERTIES COMPILE_OPTIONS "${ISOKD_AVX512_FLAGS}")
  target_compile_definitions(IsoKDCore PRIVATE ISOKD_X86_KERNELS)
endif()
add_library(IsoKD::Core ALIAS IsoKDCore)
target_include_directories(IsoKDCore PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The kernels (lanes, packets, cell walks, traversals, cell intersection; src/kernels) are
# Core's own: only the public headers of include/isokd are installed.
target_include_directories(IsoKDCore PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(IsoKDCore PUBLIC glm::glm OpenMP::OpenMP_CXX)
target_compile_definitions(IsoKDCore PRIVATE GLM_ENABLE_EXPERIMENTAL)
# -Wno-psabi: the lane walks (PacketCells.h) pass vectors wider than the baseline's registers
# only inside functions they inline.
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
