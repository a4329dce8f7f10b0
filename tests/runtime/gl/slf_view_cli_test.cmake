# SPDX-License-Identifier: Apache-2.0
# slf-view as a process, headless: a scene cooked by slf-cook (two methods) renders a
# screenshot, a side-by-side comparison with slf-render's reference prints each method's image
# PSNR; bad arguments and bad scenes give the documented exit codes; a missing asset falls back
# to the glTF materials with a warning. Run by CTest with -DSLF_VIEW=, -DSLF_COOK=,
# -DSLF_RENDER=, -DWORK_DIR= and -DSAMPLES=.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
include(${CMAKE_CURRENT_LIST_DIR}/../../cli_expect.cmake)

set(sample "${SAMPLES}/BoxTextured/glTF-Binary/BoxTextured.glb")
expect_cli(0 "" COMMAND "${SLF_COOK}" "${sample}" -o "${WORK_DIR}/cooked" --method ceob cpca --resolution 4 --angular 8x4
           --spp 4 --clusters 1 --exemplars 2 --sparsity 2 1 1 --lod-levels 2 --threads 2 --quiet)
set(scene "${WORK_DIR}/cooked/BoxTextured.ceob.glb")
set(shot "${WORK_DIR}/shot.pfm")
expect_cli(0 "wrote .*shot.pfm \\(32x24, ceob, LOD auto" COMMAND "${SLF_VIEW}" "${scene}" --screenshot "${shot}" --size 32x24)
file(SIZE "${shot}" size)
if(NOT size EQUAL 9230) # "PF\n32 24\n-1.0\n" (14 bytes) + 32*24*12
  message(FATAL_ERROR "unexpected PFM size ${size}")
endif()
expect_cli(0 "cpca, LOD 1" COMMAND "${SLF_VIEW}" "${scene}" --screenshot "${WORK_DIR}/lod.png" --size 32x24 --method cpca --lod 1
           --texel nearest --supersample 2)

# Side by side with the path-traced reference of the same view.
expect_cli(0 "" COMMAND "${SLF_RENDER}" "${sample}" -o "${WORK_DIR}/ref.pfm" --size 32x24 --spp 4 --threads 2 --quiet)
expect_cli(0 "cpca: image PSNR [0-9.]+ dB.*left to right: reference, ceob, cpca" COMMAND "${SLF_VIEW}" "${scene}"
           --screenshot "${WORK_DIR}/side.pfm" --size 32x24 --compare "${WORK_DIR}/ref.pfm")
file(SIZE "${WORK_DIR}/side.pfm" size)
if(NOT size EQUAL 29967) # 3 tiles of 32 and 2 gaps of 4: 104 x 24 pixels, header "PF\n104 24\n-1.0\n" (15 bytes)
  message(FATAL_ERROR "unexpected side-by-side PFM size ${size}")
endif()

file(READ "${shot}" before HEX)
expect_cli(2 "is neither auto nor a level" COMMAND "${SLF_VIEW}" "${scene}" --screenshot "${shot}" --lod fine)
expect_cli(2 "size" COMMAND "${SLF_VIEW}" "${scene}" --screenshot "${shot}" --size 0x10)
expect_cli(2 "but --size is 64x48" COMMAND "${SLF_VIEW}" "${scene}" --screenshot "${shot}" --size 64x48 --compare "${WORK_DIR}/ref.pfm")
expect_cli(2 "needs --screenshot" COMMAND "${SLF_VIEW}" "${scene}" --compare "${WORK_DIR}/ref.pfm")
expect_cli(2 "unknown method 'jpeg'" COMMAND "${SLF_VIEW}" "${scene}" --screenshot "${shot}" --method jpeg)
expect_cli(1 "missing.glb" COMMAND "${SLF_VIEW}" "${WORK_DIR}/missing.glb" --screenshot "${shot}")
expect_cli(1 "SLFKIT_surface_light_field" COMMAND "${SLF_VIEW}" "${sample}" --screenshot "${shot}")
file(READ "${shot}" after HEX)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "a failed run changed the existing screenshot")
endif()

# The asset gone: the scene still draws, with its glTF materials, and says so.
file(REMOVE "${WORK_DIR}/cooked/BoxTextured.ceob.slf")
expect_cli(0 "warning: .*glTF material" COMMAND "${SLF_VIEW}" "${scene}" --screenshot "${WORK_DIR}/fallback.png" --size 32x24)
