# Core unit tests: synthetic and analytic volumes only, so they run wherever Core builds.
# Tests on the real volumes of ../shared/data need a reader and live in Apps/Testing.
include(GoogleTest)
add_executable(IsoKDCoreTests
  TestAnalyticHits.cxx
  TestBadInput.cxx
  TestCamera.cxx
  TestCellIntersection.cxx
  TestCellMaskCache.cxx
  TestEnumNames.cxx
  TestHardening.cxx
  TestHostileSettings.cxx
  TestKdTree.cxx
  TestKdTreeStorage.cxx
  TestKernels.cxx
  TestLeafCells.cxx
  TestPacketCells.cxx
  TestPacketTraversal.cxx
  TestPicking.cxx
  TestRayBundle.cxx
  TestRayCaster.cxx
  TestSahTree.cxx
  TestShading.cxx
  TestShadows.cxx
  TestTraversal.cxx)
target_link_libraries(IsoKDCoreTests PRIVATE IsoKD::CoreKernels GTest::gtest_main)
if(ISOKD_X86)
  # Last, as in Core: the lanes' AVX2 and AVX-512 forms, run where the CPU has them.
  target_sources(IsoKDCoreTests PRIVATE KernelsAvx2.cxx KernelsAvx512.cxx)
  set_source_files_properties(KernelsAvx2.cxx PROPERTIES COMPILE_OPTIONS "${ISOKD_AVX2_FLAGS}")
  set_source_files_properties(KernelsAvx512.cxx PROPERTIES COMPILE_OPTIONS "${ISOKD_AVX512_FLAGS}")
  target_compile_definitions(IsoKDCoreTests PRIVATE ISOKD_X86_KERNELS)
  # No AVX code that baseline code calls in Core's library (objdump of the built library).
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME core.kernel_isolation
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_kernel_isolation.py $<TARGET_FILE:IsoKDCore>)
  set_tests_properties(core.kernel_isolation PROPERTIES LABELS Core)
endif()
target_compile_options(IsoKDCoreTests PRIVATE -Wall -Wextra -Wno-psabi) # as IsoKDCore
gtest_discover_tests(IsoKDCoreTests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS Core)
# Every Core test again with the baseline kernel (the widest the CPU has runs above).
add_test(NAME core.tests_with_sse2_kernel COMMAND IsoKDCoreTests)
set_tests_properties(core.tests_with_sse2_kernel PROPERTIES LABELS Core ENVIRONMENT ISOKD_ISA=sse2)
# Digests of the kernels' frames, compared between compilers by scripts/clang.sh.
add_executable(isokd-frame-digest FrameDigest.cxx)
target_link_libraries(isokd-frame-digest PRIVATE IsoKD::Core)
