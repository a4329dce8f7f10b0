# SPDX-License-Identifier: Apache-2.0
# Every dependency of the libraries and tools, found once for the whole build (the tests and
# benchmarks add GoogleTest and Google Benchmark). slfkitConfig.cmake.in finds the same ones for
# a consumer, per component: keep the two lists in step.
include(slfkitSystemLibraries)

find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)     # tools only
find_package(glfw3 3.3 REQUIRED) # the windows of slf-view and slf-editor only
find_package(Threads REQUIRED)

foreach(lib zstd xxhash draco stb epoxy egl imgui tinyexr)
  slfkit_system_library(${lib} _slf_found)
  if(NOT _slf_found)
    message(FATAL_ERROR "slfkit needs ${lib} (scripts/install-deps installs every dependency)")
  endif()
endforeach()

# tinygltf is header-only and compiled into slf_import (cooker/src/import/tinygltf_impl.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYGLTF REQUIRED tinygltf)
