# SPDX-License-Identifier: Apache-2.0
# Writing: the .slf writer (the layout is the runtime's slf/format/slf_format.h) and the one
# atomic write path every tool uses (staged_file.h). zstd is the imported target that
# runtime/CMakeLists.txt creates.
target_sources(slf_cooker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/slf_writer.cpp) # staged_file.cpp: in slf_image_io
target_link_libraries(slf_cooker PRIVATE PkgConfig::slf_zstd)
