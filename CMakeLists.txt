cmake_minimum_required(VERSION 3.25)
project(slfkit VERSION 0.1.0 LANGUAGES CXX)

# Options are per feature; compile flags are set per target (cmake/slf_target.cmake).
option(SLF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SLF_BUILD_BENCH "Build the benchmarks" ON)
option(SLF_WERROR "Treat warnings as errors" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(slf_target)

find_package(glm REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

add_subdirectory(tools/common)
add_subdirectory(runtime)
add_subdirectory(cooker)
add_subdirectory(runtime/gl)

if(SLF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(SLF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
