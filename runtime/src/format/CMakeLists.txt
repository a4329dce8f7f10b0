# The .slf format: the shared layout (slf_format.cpp) and the reader. zstd and xxHash come
# from Debian through pkg-config; GLOBAL so that the cooker's writer and the tests can link the
# same imported targets.
find_package(PkgConfig REQUIRED)
pkg_check_modules(slf_zstd REQUIRED IMPORTED_TARGET GLOBAL libzstd)
pkg_check_modules(slf_xxhash REQUIRED IMPORTED_TARGET GLOBAL libxxhash)

target_sources(slf_runtime PRIVATE slf_format.cpp slf_reader.cpp)
target_link_libraries(slf_runtime PRIVATE PkgConfig::slf_zstd PkgConfig::slf_xxhash)
