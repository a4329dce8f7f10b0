# SPDX-License-Identifier: Apache-2.0
# A standalone project that cooks the bundled content scene with slf_cook_assets()
# (cmake/SlfCookAssets.cmake), on fast settings (seconds, not minutes):
#
#   cmake -S examples/cook_assets -B build-assets -G Ninja \
#         -DSLF_SOURCE_DIR=$PWD -DSLF_COOK_EXECUTABLE=$PWD/build/cooker/slf-cook
#   cmake --build build-assets        # writes build-assets/assets/cornell_metals.{slf,gltf}
#   cmake --build build-assets        # ninja: no work to do
#
# Editing the scene, its .bin or cook.json re-cooks it. tests/cmake/slf_cook_assets_test.cmake
# builds this project with SLF_EXAMPLE_SCENES and SLF_EXAMPLE_CONFIG pointing at scratch copies.
cmake_minimum_required(VERSION 3.20)
project(slf_cook_assets_example NONE)

get_filename_component(_slf_default_source "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(SLF_SOURCE_DIR "${_slf_default_source}" CACHE PATH "slfkit source tree (holds cmake/SlfCookAssets.cmake)")
set(SLF_EXAMPLE_SCENES "${SLF_SOURCE_DIR}/content/cornell_metals/cornell_metals.gltf"
    CACHE STRING "Scenes to cook (a list)")
set(SLF_EXAMPLE_CONFIG "${CMAKE_CURRENT_SOURCE_DIR}/cook.json" CACHE FILEPATH "slf-cook JSON config")

# SLF_COOK_EXECUTABLE: given with -D, else found on the PATH by the module.
include("${SLF_SOURCE_DIR}/cmake/SlfCookAssets.cmake")

slf_cook_assets(TARGET example_assets
  SCENES ${SLF_EXAMPLE_SCENES}
  CONFIG "${SLF_EXAMPLE_CONFIG}"
  OPTIONS --method ceob --resolution 8 --angular 8x4 --sparsity 8,4,4 --lod-levels 2 --threads 2 --quiet
  OUTPUT_DIR assets
  CACHE_DIR slf_cache
  OUTPUTS_VAR cooked)
message(STATUS "slf_cook_assets: ${cooked}")
