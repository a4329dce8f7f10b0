# SPDX-License-Identifier: Apache-2.0
# slf_editor: the tuning panel an engine's Dear ImGui editor embeds (session, background
# encoder, reference renderer, comparisons, the panel's windows) over the cooker and the GL
# runtime's scene renderer; slf-editor: the GLFW app around it (tools/).
add_library(slf_editor src/encode_worker.cpp src/session.cpp src/compare_image.cpp src/reference_renderer.cpp
                       src/cook_job.cpp src/script.cpp src/editor_panel.cpp)
add_library(slfkit::editor ALIAS slf_editor)
target_include_directories(slf_editor PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(slf_editor PROPERTIES EXPORT_NAME editor)
target_link_libraries(slf_editor PUBLIC slfkit::cooker slfkit::view PkgConfig::slf_imgui
                                 PRIVATE nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
slf_target_defaults(slf_editor)

add_executable(slf-editor tools/slf_editor.cpp)
target_link_libraries(slf-editor PRIVATE slfkit::editor slfkit::tool glfw CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
slf_target_defaults(slf-editor)
set_target_properties(slf-editor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/editor)
