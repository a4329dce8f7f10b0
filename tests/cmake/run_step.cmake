# SPDX-License-Identifier: Apache-2.0
# Helpers for the CMake-script tests. run(<what> <command>...): runs the command, sets `out` in the
# caller to its stdout and stderr, and fails the test with both (and the command) on a nonzero
# exit. Messages start with ${RUN_STEP_TEST}; ${RUN_STEP_NOTE}, when set, is appended.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${RUN_STEP_TEST}: ${what}: exit ${rc}\ncommand: ${ARGN}\nstdout: ${out}\nstderr: ${err}\n${RUN_STEP_NOTE}")
  endif()
  set(out "${out}${err}" PARENT_SCOPE)
endfunction()

# require(<variable>...): fails the test unless each was given with -D.
function(require)
  foreach(v ${ARGN})
    if(NOT DEFINED ${v})
      message(FATAL_ERROR "${RUN_STEP_TEST}: pass -D${v}=...")
    endif()
  endforeach()
endfunction()
