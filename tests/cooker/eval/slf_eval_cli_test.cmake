# SPDX-License-Identifier: Apache-2.0
# End-to-end checks of slf-eval as a process: a small sweep writes the documented CSV, and bad
# arguments or input give the documented exit code and message without touching outputs.
# Run by CTest with -DSLF_EVAL=<binary> -DSLF_COOK=<binary> -DSCENE=<a content glTF> -DWORK_DIR=<scratch dir>.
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
file(WRITE "${WORK_DIR}/bad.rawslf" "not a cache entry")
run_eval(1 "bad.rawslf: .*not a valid .rawslf" --input "${WORK_DIR}/bad.rawslf" --csv "${csv}")
file(READ "${csv}" after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "a failed run changed the existing CSV")
endif()

# A baked object: slf-cook's cache entry (<key>.rawslf) is slf-eval input, with the bake's peak.
execute_process(COMMAND "${SLF_COOK}" "${SCENE}" -o "${WORK_DIR}/cooked" --cache "${WORK_DIR}/cache" --method cpca
                        --resolution 6 --angular 8x4 --spp 8 --clusters 2 --sparsity 4,2,2 --lod-levels 1 --quiet
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "slf-cook for the .rawslf input failed: ${err}")
endif()
file(GLOB entries "${WORK_DIR}/cache/*.rawslf")
list(LENGTH entries n)
if(NOT n EQUAL 2)
  message(FATAL_ERROR "expected two baked objects in the cache, got ${n}")
endif()
list(GET entries 0 entry)
set(baked_csv "${WORK_DIR}/baked.csv")
run_eval(0 "Sphere|Ground" --input "${entry}" --coefficients 2,4 --clusters 2 --exemplars 4 --atoms 8
         --threads 2 --quiet --csv "${baked_csv}")
file(STRINGS "${baked_csv}" lines)
list(LENGTH lines count)
if(NOT count EQUAL 9)
  message(FATAL_ERROR "expected a header and 8 rows from the baked object, got ${count}: ${lines}")
endif()
