# ctest cmake.build_testing_off: configures IsoKD with -DBUILD_TESTING=OFF and GoogleTest made
# unfindable, and checks that nothing test-only (pvpython, pvbatch, the ParaView GUI, mpiexec)
# was looked for. Arguments: -DSOURCE=<IsoKD> -DBINARY=<fresh folder> -DGENERATOR=<generator>
# -DOPTIONS=<the build's own VTK/ParaView options, ;-list>.
file(REMOVE_RECURSE "${BINARY}")
execute_process(
  COMMAND ${CMAKE_COMMAND} -S "${SOURCE}" -B "${BINARY}" -G "${GENERATOR}" -DBUILD_TESTING=OFF
    -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON ${OPTIONS}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "configure with BUILD_TESTING=OFF failed:\n${out}\n${err}")
endif()
file(STRINGS "${BINARY}/CMakeCache.txt" cache)
foreach(entry ISOKD_PVPYTHON ISOKD_PVBATCH ISOKD_PARAVIEW ISOKD_MPIEXEC GTest_DIR)
  foreach(line IN LISTS cache)
    if(line MATCHES "^${entry}:")
      message(FATAL_ERROR "BUILD_TESTING=OFF still looked for ${entry}: ${line}")
    endif()
  endforeach()
endforeach()
if(NOT EXISTS "${BINARY}/Makefile" AND NOT EXISTS "${BINARY}/build.ninja")
  message(FATAL_ERROR "no build files were generated in ${BINARY}")
endif()
message(STATUS "configured without tests: no GoogleTest, pvpython, pvbatch, paraview or mpiexec")
