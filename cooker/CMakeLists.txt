# slf_cooker: everything between a scene and an encoded asset. Links the runtime for the
# shared types and reference decoders; never the other way round.
add_library(slf_cooker
  src/codec.cpp
  src/codec_registry.cpp
  src/kmeans.cpp
  src/encode_plane.cpp
  src/encode_slf.cpp
  src/lod_metrics.cpp
  src/metrics.cpp
  src/synthetic_fig4.cpp
  src/npy_io.cpp
  src/evaluation.cpp
  src/codecs/ceob.cpp
  src/codecs/cpca.cpp
  src/codecs/sh.cpp
  src/codecs/ksvd.cpp
)
add_library(slf::cooker ALIAS slf_cooker)
target_include_directories(slf_cooker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slf_cooker PUBLIC slf::runtime Eigen3::Eigen PRIVATE TBB::tbb fmt::fmt)
slf_target_defaults(slf_cooker)
# Eigen's headers trip -Wconversion/-Wshadow; they are a dependency, not our code.
target_compile_options(slf_cooker PRIVATE -Wno-conversion -Wno-shadow)

add_subdirectory(src/import)
add_subdirectory(src/bake)
add_subdirectory(src/place)
add_subdirectory(src/slfbake)
add_subdirectory(src/render)
add_subdirectory(src/cook)
add_subdirectory(src/format)

add_executable(slf-eval tools/slf_eval.cpp)
target_link_libraries(slf-eval PRIVATE slf::cooker CLI11::CLI11 fmt::fmt)
slf_target_defaults(slf-eval)

add_executable(slf-cook tools/slf_cook.cpp)
target_link_libraries(slf-cook PRIVATE slf::cooker CLI11::CLI11 fmt::fmt)
slf_target_defaults(slf-cook)

add_executable(slf-render tools/slf_render.cpp)
target_link_libraries(slf-render PRIVATE slf::cooker CLI11::CLI11 fmt::fmt)
slf_target_defaults(slf-render)
