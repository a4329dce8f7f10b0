# slf-bench: performance goals as a measured table (never as timed tests).
add_executable(slf-bench slf_bench.cpp)
target_link_libraries(slf-bench PRIVATE slf::cooker CLI11::CLI11 fmt::fmt)
slf_target_defaults(slf-bench)
target_compile_options(slf-bench PRIVATE -Wno-conversion -Wno-shadow)
