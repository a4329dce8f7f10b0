# slf_runtime: the shipping core. GLM and fmt only: no Eigen, Embree, tinygltf or GL, so the
# format, the reference decoders and the math build and test with no display.
add_library(slf_runtime
  src/concentric_map.cpp
  src/tangent_frame.cpp
  src/hrdf_plane.cpp
  src/raw_slf.cpp
  src/encoded_plane.cpp
  src/sh_basis.cpp
  src/lod.cpp
  src/decode/decode.cpp
  src/decode/ceob_decode.cpp
  src/decode/cpca_decode.cpp
  src/decode/sh_decode.cpp
  src/decode/ksvd_decode.cpp
)
add_library(slf::runtime ALIAS slf_runtime)
target_include_directories(slf_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slf_runtime PUBLIC glm::glm PRIVATE fmt::fmt)
slf_target_defaults(slf_runtime)

add_subdirectory(src/format)
add_subdirectory(tools)
