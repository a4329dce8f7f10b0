# SPDX-License-Identifier: Apache-2.0
# slf-info links slf_runtime only: inspecting and validating assets ships with the decoder.
add_executable(slf-info slf_info.cpp)
target_link_libraries(slf-info PRIVATE slfkit::runtime slfkit::tool CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
slf_target_defaults(slf-info)
