# SPDX-License-Identifier: Apache-2.0
# Tests of the .slf format and reader; they link slf_runtime alone. The writer's tests are in
# tests/cooker/write.
target_sources(slf_runtime_tests PRIVATE
  slf_format_test.cpp
  slf_reader_test.cpp
  slf_info_test.cpp
)
target_include_directories(slf_runtime_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# zstd directly, to build hostile frames (bombs) in the tests.
target_link_libraries(slf_runtime_tests PRIVATE PkgConfig::slf_zstd)
# slf-info runs as a process; its fixtures are written under the build folder.
add_dependencies(slf_runtime_tests slf-info)
target_compile_definitions(slf_runtime_tests PRIVATE
  SLF_INFO_PATH="$<TARGET_FILE:slf-info>"
  SLF_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
