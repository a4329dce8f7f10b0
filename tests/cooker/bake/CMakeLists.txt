# SPDX-License-Identifier: Apache-2.0
# Tests of the SLF bake (suites SlfBake*).
set(SLF_BAKE_TEST_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/slf_bake_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/raw_slf_cache_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bake_frame_test.cpp
)
target_sources(slf_cooker_tests PRIVATE ${SLF_BAKE_TEST_SOURCES})
# The test target turns -Wshadow off for Eigen's sake; these tests use no Eigen.
set_source_files_properties(${SLF_BAKE_TEST_SOURCES} TARGET_DIRECTORY slf_cooker_tests
  PROPERTIES COMPILE_OPTIONS "-Wshadow")
