# SPDX-License-Identifier: Apache-2.0
# slf_tool: what every command-line tool shares (exit codes, errors and warnings, Ctrl-C, the
# progress bar). fmt only, so the runtime's tools link it without the cooker.
add_library(slf_tool STATIC src/tool.cpp)
add_library(slfkit::tool ALIAS slf_tool)
target_include_directories(slf_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slf_tool PUBLIC fmt::fmt)
slf_target_defaults(slf_tool)
