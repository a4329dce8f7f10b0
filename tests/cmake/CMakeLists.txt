# SPDX-License-Identifier: Apache-2.0
# The CMake integration (cmake/SlfCookAssets.cmake) end to end: builds examples/cook_assets with
# Ninja against this tree's slf-cook and checks that exactly the changed scenes re-cook.
if(CMAKE_GENERATOR MATCHES "Ninja")
  set(_slf_test_ninja "${CMAKE_MAKE_PROGRAM}")
else()
  find_program(SLF_TEST_NINJA NAMES ninja ninja-build DOC "ninja for the slf_cook_assets test")
  set(_slf_test_ninja "${SLF_TEST_NINJA}")
endif()

add_test(NAME slf_cook_assets COMMAND ${CMAKE_COMMAND}
  -DSLF_COOK=$<TARGET_FILE:slf-cook> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/slf_cook_assets -DNINJA=${_slf_test_ninja}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/slf_cook_assets_test.cmake)
set_tests_properties(slf_cook_assets PROPERTIES LABELS cli TIMEOUT 120
  SKIP_REGULAR_EXPRESSION "slf_cook_assets_test: SKIPPED")

# Every file of ours names its licence (LICENSE, the README).
add_test(NAME license.spdx COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/spdx_test.cmake)
set_tests_properties(license.spdx PROPERTIES LABELS unit)
