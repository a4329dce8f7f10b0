# slf_view: what slf-view and the editor draw with: a cooked scene (its geometry through the
# importer the bake used, slf_import) and its renderer over slf_runtime_gl. No bake, no codecs.
find_package(nlohmann_json 3 REQUIRED)
add_library(slf_view STATIC src/cooked_scene.cpp src/scene_renderer.cpp)
add_library(slf::view ALIAS slf_view)
target_include_directories(slf_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slf_view PUBLIC slf::runtime_gl slf::import slf::image_io PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
slf_target_defaults(slf_view)
