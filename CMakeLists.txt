# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(slfkit VERSION 0.1.0 LANGUAGES CXX)

# Options are per feature; compile flags are set per target (cmake/slf_target.cmake).
option(SLF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SLF_BUILD_BENCH "Build the benchmarks" ON)
option(SLF_WERROR "Treat warnings as errors" OFF)
set(SLF_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (scripts/test-sanitize)")
option(SLF_FUZZ "Build the libFuzzer targets (clang; tests/fuzz)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(slf_target)

# Shared libraries (-DBUILD_SHARED_LIBS=ON): every library follows it; the static pieces linked
# into them are position independent, inline functions stay hidden, and the installed tools
# find the libraries next to them.
# A sanitizer build (docs/reliability.md): every target of ours, tests included, instrumented;
# undefined behaviour aborts rather than printing and going on, so a test fails on it.
if(SLF_SANITIZE)
  add_compile_options(-fsanitize=${SLF_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${SLF_SANITIZE})
endif()

if(BUILD_SHARED_LIBS)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

include(slf_dependencies)

add_subdirectory(tools/common)
add_subdirectory(runtime)
add_subdirectory(cooker)
add_subdirectory(runtime/gl)
add_subdirectory(editor)

if(SLF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(SLF_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(slf_install)
