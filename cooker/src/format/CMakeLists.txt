# The .slf writer. The layout it writes is the runtime's (slf/slf_format.h); zstd is the
# imported target that runtime/src/format creates.
target_sources(slf_cooker PRIVATE slf_writer.cpp staged_file.cpp)
target_link_libraries(slf_cooker PRIVATE PkgConfig::slf_zstd)
