# SPDX-License-Identifier: Apache-2.0
# Tests of the .slf writer against the runtime's reader and the golden bytes
# (tests/runtime/format/golden_slf*.h).
target_sources(slf_cooker_tests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/slf_golden_writer_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/slf_writer_test.cpp
)
target_link_libraries(slf_cooker_tests PRIVATE PkgConfig::slf_zstd)
target_compile_definitions(slf_cooker_tests PRIVATE SLF_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
