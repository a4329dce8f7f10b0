# SPDX-License-Identifier: Apache-2.0
# slf_runtime: the shipping core. GLM, fmt, zstd and xxHash only: no Eigen, Embree, tinygltf or
# GL, so the format, the reference decoders and the math build and test with no display.
# Folders (include/slf/<folder>/ mirrors src/<folder>/):
#   core    the data every part shares: HRDF planes, the RawSlf, the encoded-plane layout and
#           the method table, LOD levels, Result
#   math    concentric mapping, tangent frames, YCbCr, the SH basis
#   format  the .slf layout, the asset, the reader and its diagnostics
#   decode  the CPU reference decoders, one file per method

add_library(slf_runtime
  src/core/hrdf_plane.cpp
  src/core/raw_slf.cpp
  src/core/encoded_plane.cpp
  src/core/method.cpp
  src/core/lod.cpp
  src/math/concentric_map.cpp
  src/math/tangent_frame.cpp
  src/math/sh_basis.cpp
  src/format/slf_format.cpp
  src/format/slf_diagnostics.cpp
  src/format/slf_file.cpp
  src/format/object_loader.cpp
  src/format/validate_file.cpp
  src/decode/decode.cpp
  src/decode/ceob_decode.cpp
  src/decode/cpca_decode.cpp
  src/decode/sh_decode.cpp
  src/decode/ksvd_decode.cpp
)
add_library(slfkit::runtime ALIAS slf_runtime)
# slf/core/version.h: the project version, generated into the build tree.
configure_file(src/core/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/slf/core/version.h @ONLY)
target_include_directories(slf_runtime PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include;${CMAKE_CURRENT_BINARY_DIR}/include>"
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(slf_runtime PROPERTIES EXPORT_NAME runtime)
target_link_libraries(slf_runtime PUBLIC glm::glm PRIVATE fmt::fmt PkgConfig::slf_zstd PkgConfig::slf_xxhash)
slf_target_defaults(slf_runtime)

add_subdirectory(tools)
