# SPDX-License-Identifier: Apache-2.0
# slf-view: the viewer of cooked scenes. GLFW for the window, EGL (through the runtime) headless.
add_executable(slf-view slf_view.cpp)
target_link_libraries(slf-view PRIVATE slfkit::view slfkit::tool glfw CLI11::CLI11 fmt::fmt)
slf_target_defaults(slf-view)
set_target_properties(slf-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/runtime/gl)
