# SPDX-License-Identifier: Apache-2.0
# Tests of the editor (slf_editor, slf-editor): the session and the comparisons with no UI, the
# panel through ImGui frames with no backend on the headless GL context, and a scripted run of
# the app checked against slf-cook.
add_executable(slf_editor_tests compare_image_test.cpp script_test.cpp session_test.cpp editor_panel_test.cpp)
target_include_directories(slf_editor_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(slf_editor_tests PRIVATE slfkit::editor nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(slf_editor_tests PRIVATE SLF_CONTENT_DIR="${PROJECT_SOURCE_DIR}/content"
                           SLF_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
slf_target_defaults(slf_editor_tests)
target_compile_options(slf_editor_tests PRIVATE -Wno-conversion)
gtest_discover_tests(slf_editor_tests TEST_PREFIX "editor." PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)

add_test(NAME slf_editor_cli COMMAND ${CMAKE_COMMAND}
  -DSLF_EDITOR=$<TARGET_FILE:slf-editor> -DSLF_COOK=$<TARGET_FILE:slf-cook> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/slf_editor_cli
  -DSCENE=${PROJECT_SOURCE_DIR}/content/fig4_sphere/fig4_alpha_0_05.gltf -DRUN_STEP=${PROJECT_SOURCE_DIR}/tests/cmake/run_step.cmake
  -P ${CMAKE_CURRENT_SOURCE_DIR}/slf_editor_cli_test.cmake)
set_tests_properties(slf_editor_cli PROPERTIES LABELS "cli;gl" TIMEOUT 600)

# xdnd_drop: drops a file on a window through the X11 XDND protocol, as a file manager would
# (xdotool has no drag and drop); the window test drops a scene on slf-editor with it.
find_package(X11 REQUIRED)
add_executable(xdnd_drop xdnd_drop.cpp)
target_link_libraries(xdnd_drop PRIVATE X11::X11)
slf_target_defaults(xdnd_drop)

add_test(NAME slf_editor_window COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slf_editor_window_test.sh $<TARGET_FILE:slf-editor>
  ${PROJECT_SOURCE_DIR}/content/fig4_sphere/fig4_alpha_0_05.gltf ${CMAKE_CURRENT_BINARY_DIR}/slf_editor_window $<TARGET_FILE:xdnd_drop>)
set_tests_properties(slf_editor_window PROPERTIES LABELS "cli;gl" TIMEOUT 300)
