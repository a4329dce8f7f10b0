# SPDX-License-Identifier: Apache-2.0
target_sources(slf_cooker_tests PRIVATE render_test.cpp image_compare_test.cpp)

add_test(NAME slf_render_cli COMMAND ${CMAKE_COMMAND}
  -DSLF_RENDER=$<TARGET_FILE:slf-render> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/slf_render_cli
  -DSAMPLES=${PROJECT_SOURCE_DIR}/tests/data/gltf-samples
  -P ${CMAKE_CURRENT_SOURCE_DIR}/slf_render_cli_test.cmake)
set_tests_properties(slf_render_cli PROPERTIES LABELS cli)
