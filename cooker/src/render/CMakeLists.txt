# The reference renderer and image writers: stb_image_write (PNG) and tinyexr (EXR) from Debian.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLF_RENDER_STB REQUIRED IMPORTED_TARGET stb)
find_library(SLF_TINYEXR_LIBRARY tinyexr REQUIRED)
target_sources(slf_cooker PRIVATE render.cpp render_scene.cpp)
# Image files (and the atomic write path they use) and image comparison are their own library,
# slf_image_io, which the GL viewer's screenshots and the GPU benchmark share.
add_library(slf_image_io STATIC image_io.cpp image_compare.cpp ${PROJECT_SOURCE_DIR}/cooker/src/write/staged_file.cpp)
add_library(slf::image_io ALIAS slf_image_io)
target_include_directories(slf_image_io PUBLIC ${PROJECT_SOURCE_DIR}/cooker/include)
target_link_libraries(slf_image_io PUBLIC glm::glm PRIVATE PkgConfig::SLF_RENDER_STB ${SLF_TINYEXR_LIBRARY} fmt::fmt)
slf_target_defaults(slf_image_io)
target_link_libraries(slf_cooker PUBLIC slf_image_io)
