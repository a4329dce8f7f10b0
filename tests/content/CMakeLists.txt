# SPDX-License-Identifier: Apache-2.0
# The bundled scenes of content/ cook (at reduced settings) and validate.
add_test(NAME content.scenes COMMAND ${CMAKE_COMMAND}
  -DSLF_COOK=$<TARGET_FILE:slf-cook> -DSLF_INFO=$<TARGET_FILE:slf-info> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/content_scenes -P ${CMAKE_CURRENT_SOURCE_DIR}/content_scenes_test.cmake)
set_tests_properties(content.scenes PROPERTIES LABELS cli TIMEOUT 300)
