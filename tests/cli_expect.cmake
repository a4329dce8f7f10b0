# SPDX-License-Identifier: Apache-2.0
# expect_cli(<expected exit code> <regex the output must match, or "">
#            COMMAND <program> <args...>): runs a CLI as a process, fails the test with its
# stdout and stderr when the exit code or the output is not as expected. Shared by the CLI
# test scripts (slf-eval, slf-render).
function(expect_cli expected_rc expected_text)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "COMMAND")
  execute_process(COMMAND ${arg_COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "${arg_COMMAND}: exit ${rc}, expected ${expected_rc}\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(NOT "${expected_text}" STREQUAL "" AND NOT "${out}${err}" MATCHES "${expected_text}")
    message(FATAL_ERROR "${arg_COMMAND}: output lacks '${expected_text}'\nstdout: ${out}\nstderr: ${err}")
  endif()
endfunction()
