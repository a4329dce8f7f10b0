# SPDX-License-Identifier: Apache-2.0
# Tests of sample placement (suites Place*).
set(SLF_PLACE_TEST_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/texel_placement_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/placement_mode_test.cpp
)
target_sources(slf_cooker_tests PRIVATE ${SLF_PLACE_TEST_SOURCES})
# The test target turns -Wshadow off for Eigen's sake; these tests use no Eigen.
set_source_files_properties(${SLF_PLACE_TEST_SOURCES}
  TARGET_DIRECTORY slf_cooker_tests PROPERTIES COMPILE_OPTIONS "-Wshadow")
