# SPDX-License-Identifier: Apache-2.0
# run(<what> <command>...) for the CMake-script tests: runs the command, sets `out` in the
# caller to its stdout and stderr, and fails the test with both (and the command) on a nonzero
# exit. Messages start with ${RUN_STEP_TEST}; ${RUN_STEP_NOTE}, when set, is appended.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${RUN_STEP_TEST}: ${what}: exit ${rc}\ncommand: ${ARGN}\nstdout: ${out}\nstderr: ${err}\n${RUN_STEP_NOTE}")
  endif()
  set(out "${out}${err}" PARENT_SCOPE)
endfunction()
