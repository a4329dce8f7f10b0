# SPDX-License-Identifier: Apache-2.0
# slf_cook_assets() (cmake/SlfCookAssets.cmake) end to end, through examples/cook_assets:
#
#   cmake -DSLF_COOK=<slf-cook> -DSOURCE_DIR=<slfkit source> -DWORK_DIR=<scratch>
#         [-DNINJA=<ninja>] -P slf_cook_assets_test.cmake
#
# 1. The example as shipped (content/cornell_metals) configures and cooks.
# 2. On scratch copies of that scene (room_a.gltf + room_a.bin, room_b.gltf + room_b.bin) and of
#    cook.json, with Ninja: the first build cooks both; a second build has no work to do; touching
#    one scene, or one scene's .bin (known to Ninja only through slf-cook's depfile), or deleting
#    one output re-cooks exactly that scene; touching the config re-cooks both.
# Which scenes were cooked is read from the build's output (each cook prints its COMMENT,
# "slf-cook <scene>"); `ninja -n -d explain` must name the .bin as the reason for its re-cook.
# Prints "slf_cook_assets_test: SKIPPED" (the test's SKIP_REGULAR_EXPRESSION) without ninja.

cmake_minimum_required(VERSION 3.20)

set(RUN_STEP_TEST slf_cook_assets_test)
include("${CMAKE_CURRENT_LIST_DIR}/run_step.cmake")
require(SLF_COOK SOURCE_DIR WORK_DIR)
if(NOT NINJA)
  find_program(NINJA NAMES ninja ninja-build)
endif()
if(NOT NINJA)
  message("slf_cook_assets_test: SKIPPED: no ninja found")
  return()
endif()

set(example "${SOURCE_DIR}/examples/cook_assets")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")


function(configure build)
  run("configure ${build}" "${CMAKE_COMMAND}" -S "${example}" -B "${build}" -G Ninja
      "-DCMAKE_MAKE_PROGRAM=${NINJA}" "-DSLF_SOURCE_DIR=${SOURCE_DIR}" "-DSLF_COOK_EXECUTABLE=${SLF_COOK}" ${ARGN})
endfunction()

# build(<step> <build dir> [COOKED <scene names>...]): builds, then checks that exactly the named
# scenes were cooked (none: "no work to do").
function(build step dir)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "COOKED")
  run("${step}: build" "${NINJA}" -C "${dir}" -j 2)
  foreach(name room_a room_b cornell_metals)
    set(cooked FALSE)
    if(out MATCHES "\\] slf-cook [^\n]*/${name}\\.gltf")
      set(cooked TRUE)
    endif()
    set(expected FALSE)
    if(name IN_LIST arg_COOKED)
      set(expected TRUE)
    endif()
    if(NOT cooked STREQUAL expected)
      message(FATAL_ERROR "slf_cook_assets_test: ${step}: ${name} cooked: ${cooked}, expected ${expected}\n${out}")
    endif()
  endforeach()
  if(NOT arg_COOKED AND NOT out MATCHES "ninja: no work to do")
    message(FATAL_ERROR "slf_cook_assets_test: ${step}: expected no work to do\n${out}")
  endif()
endfunction()

function(expect_files)
  foreach(f IN LISTS ARGN)
    if(NOT EXISTS "${f}")
      message(FATAL_ERROR "slf_cook_assets_test: missing output ${f}")
    endif()
  endforeach()
endfunction()

# ---- 1. the example as shipped ----
set(b "${WORK_DIR}/default")
configure("${b}")
build("shipped example" "${b}" COOKED cornell_metals)
expect_files("${b}/assets/cornell_metals.slf" "${b}/assets/cornell_metals.gltf")
file(READ "${b}/assets/cornell_metals.gltf" text)
if(NOT text MATCHES "SLFKIT_surface_light_field")
  message(FATAL_ERROR "slf_cook_assets_test: the cooked glTF does not reference the asset")
endif()
build("shipped example, again" "${b}")

# ---- 2. incrementality on scratch copies ----
set(scenes "${WORK_DIR}/scenes")
file(MAKE_DIRECTORY "${scenes}")
file(READ "${SOURCE_DIR}/content/cornell_metals/cornell_metals.gltf" gltf)
foreach(name room_a room_b)
  string(REPLACE "\"cornell_metals.bin\"" "\"${name}.bin\"" renamed "${gltf}")
  if(renamed STREQUAL gltf)
    message(FATAL_ERROR "slf_cook_assets_test: cornell_metals.gltf does not reference cornell_metals.bin")
  endif()
  file(WRITE "${scenes}/${name}.gltf" "${renamed}")
  file(COPY_FILE "${SOURCE_DIR}/content/cornell_metals/cornell_metals.bin" "${scenes}/${name}.bin")
endforeach()
file(COPY_FILE "${example}/cook.json" "${scenes}/cook.json")

set(b "${WORK_DIR}/build")
set(a "${b}/assets")
# An initial cache (-C) carries the list: a ';' would not survive the -D argument's trip through
# the helper functions.
file(WRITE "${WORK_DIR}/scratch_scenes.cmake"
     "set(SLF_EXAMPLE_SCENES \"${scenes}/room_a.gltf;${scenes}/room_b.gltf\" CACHE STRING \"\")\n"
     "set(SLF_EXAMPLE_CONFIG \"${scenes}/cook.json\" CACHE FILEPATH \"\")\n")
configure("${b}" -C "${WORK_DIR}/scratch_scenes.cmake")
build("first build" "${b}" COOKED room_a room_b)
expect_files("${a}/room_a.slf" "${a}/room_a.gltf" "${a}/room_a.bin" "${a}/room_b.slf" "${a}/room_b.gltf"
             "${a}/room_b.bin")
build("second build" "${b}")
run("explain, nothing changed" "${NINJA}" -C "${b}" -n -d explain)
if(out MATCHES "ninja explain:")
  message(FATAL_ERROR "slf_cook_assets_test: ninja -d explain finds something dirty after a no-op build\n${out}")
endif()

file(TOUCH "${scenes}/room_a.gltf")
build("touched room_a.gltf" "${b}" COOKED room_a)
build("touched room_a.gltf, again" "${b}")

# The .bin is no DEPENDS of the command: only slf-cook's depfile names it.
file(TOUCH "${scenes}/room_b.bin")
run("explain, room_b.bin touched" "${NINJA}" -C "${b}" -n -d explain)
if(NOT out MATCHES "room_b\\.bin")
  message(FATAL_ERROR "slf_cook_assets_test: ninja -d explain does not name room_b.bin as the reason\n${out}")
endif()
build("touched room_b.bin" "${b}" COOKED room_b)
build("touched room_b.bin, again" "${b}")

file(REMOVE "${a}/room_a.gltf")
build("deleted room_a.gltf output" "${b}" COOKED room_a)
expect_files("${a}/room_a.gltf")

file(TOUCH "${scenes}/cook.json")
build("touched cook.json" "${b}" COOKED room_a room_b)
build("touched cook.json, again" "${b}")

message(STATUS "slf_cook_assets_test: passed")
