# SPDX-License-Identifier: Apache-2.0
# A project outside slfkit that uses an installed slfkit, as an engine or a build pipeline
# would: find_package() only, no path into slfkit's source or build tree.
# tests/consumer/consumer_test.cmake installs slfkit into a temporary prefix and builds this
# with CMAKE_PREFIX_PATH set to that prefix and SLF_CONSUMER_SCENE to a copy of a content scene.
cmake_minimum_required(VERSION 3.25)
project(slfkit_consumer LANGUAGES CXX)

find_package(slfkit 0.1 CONFIG REQUIRED COMPONENTS runtime cooker runtime_gl view editor)
message(STATUS "slfkit ${slfkit_VERSION}: shaders in ${slfkit_SHADER_DIR}")

set(SLF_CONSUMER_SCENE "" CACHE FILEPATH "glTF scene to cook")
if(NOT SLF_CONSUMER_SCENE)
  message(FATAL_ERROR "pass -DSLF_CONSUMER_SCENE=<scene.gltf>")
endif()

# The cook, at settings that take seconds: slf_cook_assets() runs the installed slf-cook.
slf_cook_assets(TARGET consumer_assets
  SCENES "${SLF_CONSUMER_SCENE}"
  OPTIONS --method ceob --resolution 8 --angular 8x4 --clusters 4 --exemplars 4 --sparsity 8,4,4 --spp 8
          --lod-levels 2 --threads 2 --quiet
  OUTPUT_DIR assets
  OUTPUTS_VAR cooked)

# An engine's runtime: the reader and a reference decode (slfkit::runtime alone).
add_executable(decode_sample decode_sample.cpp)
target_link_libraries(decode_sample PRIVATE slfkit::runtime)

# Every other library's link interface resolves: the viewer's scene loader (runtime_gl, import,
# image_io) and the cooker's codec table.
add_executable(load_cooked load_cooked.cpp)
target_link_libraries(load_cooked PRIVATE slfkit::view slfkit::cooker)

add_executable(embed_editor embed_editor.cpp)
target_link_libraries(embed_editor PRIVATE slfkit::editor)

get_filename_component(_stem "${SLF_CONSUMER_SCENE}" NAME_WE)
enable_testing()
add_test(NAME decode_sample COMMAND decode_sample ${CMAKE_CURRENT_BINARY_DIR}/assets/${_stem}.slf)
add_test(NAME load_cooked COMMAND load_cooked ${CMAKE_CURRENT_BINARY_DIR}/assets/${_stem}.gltf)
add_test(NAME embed_editor COMMAND embed_editor ${SLF_CONSUMER_SCENE} ${CMAKE_CURRENT_BINARY_DIR}/editor-work)
