# SPDX-License-Identifier: Apache-2.0
# slf-bench: performance goals as a measured table (never as timed tests).
add_executable(slf-bench slf_bench.cpp)
target_link_libraries(slf-bench PRIVATE slfkit::cooker CLI11::CLI11 fmt::fmt)
slf_target_defaults(slf-bench)
target_compile_options(slf-bench PRIVATE -Wno-conversion -Wno-shadow)

# slf-bake-bench: the bake's rays/s against raw Embree and shared_incident vs per_direction at
# equal RMSE (docs/bake.md, "Measurement"). It calls rtcIntersect1 / rtcOccluded1 itself.
add_executable(slf-bake-bench bake_bench.cpp)
target_link_libraries(slf-bake-bench PRIVATE slfkit::cooker embree TBB::tbb CLI11::CLI11 fmt::fmt)
slf_target_defaults(slf-bake-bench)
target_compile_options(slf-bake-bench PRIVATE -Wno-conversion -Wno-shadow)
target_compile_definitions(slf-bake-bench PRIVATE SLF_DUCK_GLTF="${PROJECT_SOURCE_DIR}/tests/data/gltf-samples/Duck/glTF/Duck.gltf")

# Measurements that print a table (docs/bake.md "Measurement", docs/format.md "Measured sizes").
add_executable(slf-bake-speedup-bench bake_speedup_bench.cpp)
target_include_directories(slf-bake-speedup-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests) # the test scenes
target_link_libraries(slf-bake-speedup-bench PRIVATE slfkit::cooker embree TBB::tbb fmt::fmt)
slf_target_defaults(slf-bake-speedup-bench)
target_compile_options(slf-bake-speedup-bench PRIVATE -Wno-conversion -Wno-shadow)

add_executable(slf-format-bench format_bench.cpp)
target_link_libraries(slf-format-bench PRIVATE slfkit::cooker fmt::fmt)
slf_target_defaults(slf-format-bench)
target_compile_options(slf-format-bench PRIVATE -Wno-conversion -Wno-shadow)

# slf-gpu-bench: the GPU runtime's frame times, image PSNR, bytes and streaming times
# (docs/runtime.md, "Measured"), headless through EGL.
add_executable(slf-gpu-bench gpu_bench.cpp)
target_link_libraries(slf-gpu-bench PRIVATE slfkit::view CLI11::CLI11 fmt::fmt)
slf_target_defaults(slf-gpu-bench)

# slf-ceob-bench: CEOB training per cluster (levels, sweeps, seconds) and the object's encode
# time, bytes and PSNR on a baked RawSlf (docs/codecs.md, "Training, measured").
add_executable(slf-ceob-bench ceob_bench.cpp)
target_link_libraries(slf-ceob-bench PRIVATE slfkit::cooker CLI11::CLI11 fmt::fmt)
slf_target_defaults(slf-ceob-bench)
target_compile_options(slf-ceob-bench PRIVATE -Wno-conversion -Wno-shadow)
