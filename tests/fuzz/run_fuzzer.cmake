# SPDX-License-Identifier: Apache-2.0
# One fuzz.* test (tests/fuzz/CMakeLists.txt):
#   cmake -DFUZZER=<binary> -DSECONDS=<s> -DCORPUS=<grown corpus> -DSEEDS=<seed folder>
#         -DREGRESSIONS=<folder> -DARTIFACTS=<folder> -P run_fuzzer.cmake
# First replays every input in REGRESSIONS (crashes found before, kept as files in the
# repository), then fuzzes for SECONDS from CORPUS and SEEDS. A crash, leak, sanitizer report,
# timeout (10 s on one input) or out-of-memory (2 GiB) fails the test and leaves the input in
# ARTIFACTS, named in the message: copy it into REGRESSIONS with the fix.
cmake_minimum_required(VERSION 3.25)
file(MAKE_DIRECTORY "${ARTIFACTS}" "${CORPUS}")
set(limits -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10)
file(GLOB regressions "${REGRESSIONS}/*")
if(regressions)
  execute_process(COMMAND "${FUZZER}" ${limits} ${regressions} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run_fuzzer: a regression input fails again:\n${out}")
  endif()
  list(LENGTH regressions n)
  message(STATUS "run_fuzzer: ${n} regression inputs pass")
endif()
execute_process(COMMAND "${FUZZER}" ${limits} -max_total_time=${SECONDS} -print_final_stats=1
                        "-artifact_prefix=${ARTIFACTS}/" "${CORPUS}" "${SEEDS}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" execs "${out}")
string(REGEX MATCH "stat::peak_rss_mb: *[0-9]+" rss "${out}")
string(REGEX MATCHALL "cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*" progress "${out}")
list(POP_BACK progress last)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run_fuzzer: ${FUZZER} failed (exit ${rc}); the input is in ${ARTIFACTS}:\n${out}")
endif()
message(STATUS "run_fuzzer: ${execs}, ${rss}, ${last}")
