# SPDX-License-Identifier: Apache-2.0
# The cooker's command-line tools: thin layers over library entry points.
foreach(tool slf-eval slf-cook slf-render)
  string(REPLACE "-" "_" source ${tool})
  add_executable(${tool} ${source}.cpp)
  target_link_libraries(${tool} PRIVATE slfkit::cooker slfkit::tool CLI11::CLI11 fmt::fmt)
  slf_target_defaults(${tool})
endforeach()
# The documented paths (README): build/cooker/slf-cook, build/cooker/slf-render, build/cooker/slf-eval.
set_target_properties(slf-eval slf-cook slf-render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/cooker)
