# SPDX-License-Identifier: Apache-2.0
add_test(NAME slf_cook_cli COMMAND ${CMAKE_COMMAND}
  -DSLF_COOK=$<TARGET_FILE:slf-cook> -DSLF_INFO=$<TARGET_FILE:slf-info>
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/slf_cook_cli
  -DSAMPLES=${PROJECT_SOURCE_DIR}/tests/data/gltf-samples -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/slf_cook_cli_test.cmake)
set_tests_properties(slf_cook_cli PROPERTIES LABELS cli)

target_sources(slf_cooker_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cook_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cook_config_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/emissive_scene_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cooked_tangents_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/target_search_test.cpp)
target_link_libraries(slf_cooker_tests PRIVATE nlohmann_json::nlohmann_json fmt::fmt)

# The bad-input corpus through the tools: exit code, message, previous outputs intact.
add_test(NAME cooker.bad_inputs COMMAND ${CMAKE_COMMAND}
  -DSLF_COOK=$<TARGET_FILE:slf-cook> -DSLF_INFO=$<TARGET_FILE:slf-info> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/bad_inputs -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs_test.cmake)
set_tests_properties(cooker.bad_inputs PROPERTIES LABELS cli TIMEOUT 300)

# Concurrent cooks sharing a cache, cooks killed with SIGKILL, corrupted cache entries.
add_test(NAME cooker.cook_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cook_faults_test.sh
  $<TARGET_FILE:slf-cook> $<TARGET_FILE:slf-info> ${PROJECT_SOURCE_DIR}/content/cornell_metals/cornell_metals.gltf
  ${CMAKE_CURRENT_BINARY_DIR}/cook_faults)
set_tests_properties(cooker.cook_faults PROPERTIES LABELS cli TIMEOUT 600)
