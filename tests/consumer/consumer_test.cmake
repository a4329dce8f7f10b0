# SPDX-License-Identifier: Apache-2.0
# The installed package end to end (CTest package.consumer):
#
#   cmake -DBUILD_DIR=<slfkit build> -DSOURCE_DIR=<slfkit source> -DCXX=<c++> -DNINJA=<ninja>
#         -P consumer_test.cmake
#   cmake -DPREFIX=/usr -DSOURCE_DIR=... -DCXX=... -DNINJA=... -P consumer_test.cmake
#         (an slfkit already installed there, e.g. by the .deb: scripts/check-deb)
#
# 1. `cmake --install` into a fresh prefix outside both trees (or PREFIX as it is); the
#    installed CMake and pkg-config files name neither tree.
# 2. tests/consumer (copied out of the tree) configures with CMAKE_PREFIX_PATH=<prefix> only,
#    cooks a copy of content/cornell_metals with slf_cook_assets() (the installed slf-cook,
#    found by the package, not on the PATH), builds a runtime-only and a view+cooker program,
#    and runs both on the cooked asset; its build files name neither tree either.
# 3. The runtime program again, compiled with nothing but `pkg-config slfkit-runtime`.
cmake_minimum_required(VERSION 3.25)
set(RUN_STEP_TEST consumer_test)
include("${CMAKE_CURRENT_LIST_DIR}/../cmake/run_step.cmake")
require(SOURCE_DIR CXX NINJA)

string(RANDOM LENGTH 8 tag)
set(tmp "$ENV{TMPDIR}")
if(NOT tmp)
  set(tmp /tmp)
endif()
set(work "${tmp}/slfkit-consumer-${tag}")
file(REMOVE_RECURSE "${work}")
file(MAKE_DIRECTORY "${work}")
if(PREFIX)
  set(prefix "${PREFIX}")
elseif(BUILD_DIR)
  set(prefix "${work}/prefix")
else()
  message(FATAL_ERROR "consumer_test: pass -DBUILD_DIR=... (install it) or -DPREFIX=... (installed there)")
endif()

set(RUN_STEP_NOTE "(work folder kept: ${work})")

# no_tree_paths(<what> <files>...): none of the files mentions the source or the build tree.
function(no_tree_paths what)
  foreach(f ${ARGN})
    file(READ "${f}" text)
    foreach(tree "${SOURCE_DIR}" ${BUILD_DIR})
      string(FIND "${text}" "${tree}/" at)
      if(NOT at EQUAL -1)
        message(FATAL_ERROR "consumer_test: ${what}: ${f} names ${tree}")
      endif()
    endforeach()
  endforeach()
endfunction()

# ---- 1. install ----
if(NOT PREFIX)
  run("install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
endif()
file(GLOB package_files "${prefix}/lib*/cmake/slfkit/*.cmake" "${prefix}/lib/*/cmake/slfkit/*.cmake"
     "${prefix}/lib*/pkgconfig/slfkit-*.pc" "${prefix}/lib/*/pkgconfig/slfkit-*.pc")
list(LENGTH package_files n)
if(n LESS 5)
  message(FATAL_ERROR "consumer_test: only ${n} CMake/pkg-config files installed: ${package_files}")
endif()
no_tree_paths("installed package" ${package_files})
foreach(f bin/slf-cook bin/slf-info bin/slf-view bin/slf-editor include/slf/editor/editor_panel.h include/slf/core/version.h include/slf/format/slf_reader.h
          include/slf/cook/cook/cook.h include/slf/gl/streamer.h include/slf/view/scene_renderer.h)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "consumer_test: ${f} not installed")
  endif()
endforeach()
if(NOT EXISTS "${prefix}/share/slfkit/shaders/slf_layout.h" OR NOT EXISTS "${prefix}/share/slfkit/shaders/decode/ceob.glsl")
  message(FATAL_ERROR "consumer_test: the shaders are not installed")
endif()
run("slf-cook --version" "${prefix}/bin/slf-cook" --version)
if(NOT out MATCHES "^slf-cook [0-9]+\\.[0-9]+\\.[0-9]+")
  message(FATAL_ERROR "consumer_test: slf-cook --version printed '${out}'")
endif()

# ---- 2. the consumer project ----
file(COPY "${SOURCE_DIR}/tests/consumer/" DESTINATION "${work}/src" PATTERN "consumer_test.cmake" EXCLUDE)
file(COPY "${SOURCE_DIR}/content/cornell_metals/cornell_metals.gltf" "${SOURCE_DIR}/content/cornell_metals/cornell_metals.bin"
     DESTINATION "${work}/scene")
run("configure" "${CMAKE_COMMAND}" -S "${work}/src" -B "${work}/build" -G Ninja "-DCMAKE_MAKE_PROGRAM=${NINJA}"
    "-DCMAKE_CXX_COMPILER=${CXX}" -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
    "-DSLF_CONSUMER_SCENE=${work}/scene/cornell_metals.gltf")
file(STRINGS "${work}/build/CMakeCache.txt" cook_exe REGEX "^SLF_COOK_EXECUTABLE")
if(NOT cook_exe MATCHES "slfkit::slf-cook")
  message(FATAL_ERROR "consumer_test: slf_cook_assets() did not pick the package's slf-cook: ${cook_exe}")
endif()
run("build" "${NINJA}" -C "${work}/build" -j 2)
no_tree_paths("consumer build" "${work}/build/build.ninja" "${work}/build/CMakeCache.txt")
run("consumer tests" "${CMAKE_CTEST_COMMAND}" --test-dir "${work}/build" --output-on-failure)
message(STATUS "consumer_test: the consumer project built, cooked and ran against ${prefix}")

# ---- 3. pkg-config ----
find_program(PKG_CONFIG pkg-config REQUIRED)
file(GLOB pc_dirs LIST_DIRECTORIES true "${prefix}/lib*/pkgconfig" "${prefix}/lib/*/pkgconfig")
string(REPLACE ";" ":" pc_path "${pc_dirs}")
set(ENV{PKG_CONFIG_PATH} "${pc_path}")
run("pkg-config" "${PKG_CONFIG}" --cflags --libs slfkit-runtime)
string(STRIP "${out}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run("pkg-config libdir" "${PKG_CONFIG}" --variable=libdir slfkit-runtime)
string(STRIP "${out}" libdir)
# The rpath: a shared build's libraries are not on the loader's path in a temporary prefix.
run("compile with pkg-config" "${CXX}" -O1 "${work}/src/decode_sample.cpp" -o "${work}/decode_sample_pc" ${flags}
    "-Wl,-rpath,${libdir}")
run("run the pkg-config build" "${work}/decode_sample_pc" "${work}/build/assets/cornell_metals.slf")
message(STATUS "consumer_test: pkg-config build ran: ${out}")

file(REMOVE_RECURSE "${work}")
