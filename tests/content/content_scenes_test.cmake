# SPDX-License-Identifier: Apache-2.0
# Every bundled scene (content/*/*.gltf) cooks at reduced settings with its own cook.json's
# methods, and every asset validates (CTest content.scenes; content/README.md):
#   cmake -DSLF_COOK=<slf-cook> -DSLF_INFO=<slf-info> -DSOURCE_DIR=<slfkit> -DWORK_DIR=<scratch>
#         -P content_scenes_test.cmake
cmake_minimum_required(VERSION 3.25)
set(RUN_STEP_TEST content_scenes_test)
include("${CMAKE_CURRENT_LIST_DIR}/../cmake/run_step.cmake")
require(SLF_COOK SLF_INFO SOURCE_DIR WORK_DIR)
file(REMOVE_RECURSE "${WORK_DIR}")
file(GLOB scenes "${SOURCE_DIR}/content/*/*.gltf")
list(LENGTH scenes n)
if(n LESS 4)
  message(FATAL_ERROR "content_scenes_test: only ${n} scenes under ${SOURCE_DIR}/content")
endif()
foreach(scene ${scenes})
  get_filename_component(stem "${scene}" NAME_WE)
  get_filename_component(dir "${scene}" DIRECTORY)
  # The scene's own config (its methods and per-object keys), with the sizes overridden small.
  run("cook ${stem}" "${SLF_COOK}" "${scene}" -o "${WORK_DIR}/${stem}" --config "${dir}/cook.json"
      --resolution 8 --angular 8x4 --spp 8 --clusters 2 --exemplars 8 --sparsity 8,4,4 --lod-levels 2
      --threads 2 --quiet --report "${WORK_DIR}/${stem}.json")
  file(GLOB assets "${WORK_DIR}/${stem}/*.slf")
  if(NOT assets)
    message(FATAL_ERROR "content_scenes_test: ${stem} wrote no .slf")
  endif()
  foreach(asset ${assets})
    run("validate ${asset}" "${SLF_INFO}" "${asset}" --validate)
  endforeach()
  list(LENGTH assets k)
  message(STATUS "content_scenes_test: ${stem}: ${k} assets valid")
endforeach()
