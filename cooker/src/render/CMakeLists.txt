# SPDX-License-Identifier: Apache-2.0
# The reference renderer and image writers: stb_image_write (PNG) and tinyexr (EXR) from Debian.
target_sources(slf_cooker PRIVATE render.cpp render_scene.cpp)
# Image files (and the atomic write path they use) and image comparison are their own library,
# slf_image_io, which the GL viewer's screenshots and the GPU benchmark share.
add_library(slf_image_io image_io.cpp image_compare.cpp ${PROJECT_SOURCE_DIR}/cooker/src/write/staged_file.cpp)
add_library(slfkit::image_io ALIAS slf_image_io)
target_include_directories(slf_image_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cooker/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(slf_image_io PROPERTIES EXPORT_NAME image_io)
target_link_libraries(slf_image_io PUBLIC glm::glm PRIVATE PkgConfig::slf_stb slf_tinyexr fmt::fmt)
slf_target_defaults(slf_image_io)
target_link_libraries(slf_cooker PUBLIC slf_image_io)
