# The reference renderer and image writers: stb_image_write (PNG) and tinyexr (EXR) from Debian.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLF_RENDER_STB REQUIRED IMPORTED_TARGET stb)
find_library(SLF_TINYEXR_LIBRARY tinyexr REQUIRED)
target_sources(slf_cooker PRIVATE render.cpp render_scene.cpp image_io.cpp)
target_link_libraries(slf_cooker PRIVATE PkgConfig::SLF_RENDER_STB ${SLF_TINYEXR_LIBRARY})
