# slf-info links slf_runtime only: inspecting and validating assets ships with the decoder.
find_package(nlohmann_json 3 REQUIRED)
add_executable(slf-info slf_info.cpp)
target_link_libraries(slf-info PRIVATE slf::runtime slf::tool CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
slf_target_defaults(slf-info)
