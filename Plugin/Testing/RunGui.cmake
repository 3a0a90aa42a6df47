# Runs the ParaView GUI on test_plugin.py (paraview --script ... --exit) and fails unless the
# script wrote "passed" to RESULT. Arguments: PARAVIEW, SCRIPT, ARGS (one string), RESULT.
file(REMOVE "${RESULT}")
set(ENV{ISOKD_TEST_ARGS} "${ARGS}")
set(ENV{ISOKD_TEST_RESULT} "${RESULT}")
execute_process(COMMAND "${PARAVIEW}" "--script=${SCRIPT}" --exit TIMEOUT 120 RESULT_VARIABLE status
  OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT EXISTS "${RESULT}")
  message(FATAL_ERROR "paraview (status ${status}) wrote no result:\n${out}\n${err}")
endif()
file(READ "${RESULT}" verdict)
if(NOT verdict MATCHES "passed")
  message(FATAL_ERROR "the GUI screenshot differs from the baseline: ${verdict}")
endif()
