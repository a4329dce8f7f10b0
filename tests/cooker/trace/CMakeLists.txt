# SPDX-License-Identifier: Apache-2.0
# Tests of the path tracer, BSDFs, lights and the Embree scene (suites Bake*).
target_sources(slf_cooker_tests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/bsdf_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/embree_scene_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ggx_float_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/path_tracer_test.cpp
)
# The test target turns -Wshadow off for Eigen's sake; these tests use no Eigen.
set_source_files_properties(
  ${CMAKE_CURRENT_SOURCE_DIR}/bsdf_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/embree_scene_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ggx_float_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/path_tracer_test.cpp
  TARGET_DIRECTORY slf_cooker_tests PROPERTIES COMPILE_OPTIONS "-Wshadow")
