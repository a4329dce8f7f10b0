# slf_runtime: the shipping core. GLM, fmt, zstd and xxHash only: no Eigen, Embree, tinygltf or
# GL, so the format, the reference decoders and the math build and test with no display.
# Folders (include/slf/<folder>/ mirrors src/<folder>/):
#   core    the data every part shares: HRDF planes, the RawSlf, the encoded-plane layout and
#           the method table, LOD levels, Result
#   math    concentric mapping, tangent frames, YCbCr, the SH basis
#   format  the .slf layout, the asset, the reader and its diagnostics
#   decode  the CPU reference decoders, one file per method
find_package(PkgConfig REQUIRED)
# GLOBAL: the cooker's writer and the tests link the same imported targets.
pkg_check_modules(slf_zstd REQUIRED IMPORTED_TARGET GLOBAL libzstd)
pkg_check_modules(slf_xxhash REQUIRED IMPORTED_TARGET GLOBAL libxxhash)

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
add_library(slf::runtime ALIAS slf_runtime)
target_include_directories(slf_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slf_runtime PUBLIC glm::glm PRIVATE fmt::fmt PkgConfig::slf_zstd PkgConfig::slf_xxhash)
slf_target_defaults(slf_runtime)

add_subdirectory(tools)
