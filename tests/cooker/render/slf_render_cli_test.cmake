# SPDX-License-Identifier: Apache-2.0
# slf-render as a process: a small render of a shared sample writes the image; bad arguments
# and bad scenes give the documented exit codes and leave an existing output untouched.
# Run by CTest with -DSLF_RENDER=<binary> -DWORK_DIR=<scratch> -DSAMPLES=<gltf-samples dir>.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

include(${CMAKE_CURRENT_LIST_DIR}/../../cli_expect.cmake)
macro(run_render expected_rc expected_text)
  expect_cli(${expected_rc} "${expected_text}" COMMAND "${SLF_RENDER}" ${ARGN})
endmacro()

set(box "${SAMPLES}/Box/glTF-Binary/Box.glb")
if(NOT EXISTS "${box}")
  message(FATAL_ERROR "${box} not found: the samples are part of the repository (tests/data/gltf-samples)")
endif()
set(out "${WORK_DIR}/box.pfm")
run_render(0 "wrote" "${box}" -o "${out}" --size 32x24 --spp 4 --threads 2)
file(SIZE "${out}" size)
if(NOT size EQUAL 9230) # "PF\n32 24\n-1.0\n" (14 bytes) + 32*24*12
  message(FATAL_ERROR "unexpected PFM size ${size}")
endif()
file(READ "${out}" before HEX)

run_render(2 "size" "${box}" -o "${out}" --size 0x10)
run_render(2 "unknown image format" "${box}" -o "${WORK_DIR}/box.jpg")
run_render(2 "go together" "${box}" -o "${out}" --look-from 1,2,3)
run_render(2 "camera 5 does not exist" "${box}" -o "${out}" --camera 5)
run_render(1 "missing.gltf" "${WORK_DIR}/missing.gltf" -o "${out}")
file(WRITE "${WORK_DIR}/bad.gltf" "{ not json")
run_render(1 "bad.gltf" "${WORK_DIR}/bad.gltf" -o "${out}")
file(READ "${out}" after HEX)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "a failed run changed the existing output")
endif()
