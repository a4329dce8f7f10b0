# SPDX-License-Identifier: Apache-2.0
# End-to-end checks of slf-eval as a process: a small sweep writes the documented CSV, and bad
# arguments or input give the documented exit code and message without touching outputs.
# Run by CTest with -DSLF_EVAL=<binary> -DWORK_DIR=<scratch dir>.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

include(${CMAKE_CURRENT_LIST_DIR}/../../cli_expect.cmake)
macro(run_eval expected_rc expected_text)
  expect_cli(${expected_rc} "${expected_text}" COMMAND "${SLF_EVAL}" ${ARGN})
endmacro()

set(csv "${WORK_DIR}/results.csv")
run_eval(0 "PSNR Eq.5" --synthetic fig4 --spatial 6 --roughness 0.05 --coefficients 2,4 --clusters 2
         --exemplars 4 --atoms 8 --threads 2 --quiet --csv "${csv}")
file(STRINGS "${csv}" lines)
list(LENGTH lines count)
if(NOT count EQUAL 9)
  message(FATAL_ERROR "expected a header and 8 rows (4 methods x 2 counts), got ${count}: ${lines}")
endif()
list(GET lines 0 header)
if(NOT header STREQUAL "roughness,method,coefficients,psnr_eq5,psnr,bytes")
  message(FATAL_ERROR "unexpected CSV header: ${header}")
endif()
foreach(method ceob cpca ksvd sh)
  if(NOT "${lines}" MATCHES "0.05,${method},4,[0-9.]+,[0-9.]+,[0-9]+")
    message(FATAL_ERROR "no ${method} row at 4 coefficients: ${lines}")
  endif()
endforeach()
file(READ "${csv}" before)

# Invalid arguments: exit 2, a message, and the existing CSV untouched.
run_eval(2 "clusters" --synthetic fig4 --clusters 0 --csv "${csv}")
run_eval(2 "unknown method 'jpeg'" --synthetic fig4 --methods ceob,jpeg --csv "${csv}")
run_eval(2 "" --synthetic fig4 --no-such-flag)
run_eval(2 "exactly one of" --csv "${csv}")
run_eval(2 "needs --peak" --input "${csv}")
run_eval(2 "exceeds the number of HRDFs|exceeds the [0-9]+ HRDFs" --synthetic fig4 --spatial 2 --clusters 9 --quiet
         --csv "${csv}")
run_eval(2 "ksvd: t .* = 4 is out of range .*t <= k = 2" --synthetic fig4 --spatial 4 --atoms 2 --coefficients 4 --quiet --csv "${csv}")

# Invalid input data: exit 1, the file named.
file(WRITE "${WORK_DIR}/bad.npy" "this is not numpy")
run_eval(1 "bad.npy" --input "${WORK_DIR}/bad.npy" --peak 10 --csv "${csv}")
file(READ "${csv}" after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "a failed run changed the existing CSV")
endif()
