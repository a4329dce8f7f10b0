# SPDX-License-Identifier: Apache-2.0
# slf_view: what slf-view and the editor draw with: a cooked scene (its geometry through the
# importer the bake used, slf_import) and its renderer over slf_runtime_gl. No bake, no codecs.
add_library(slf_view src/cooked_scene.cpp src/scene_renderer.cpp)
add_library(slfkit::view ALIAS slf_view)
target_include_directories(slf_view PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(slf_view PROPERTIES EXPORT_NAME view)
target_link_libraries(slf_view PUBLIC slfkit::runtime_gl slfkit::import slfkit::image_io PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
slf_target_defaults(slf_view)
