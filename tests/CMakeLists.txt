include(GoogleTest)

# One test executable per library, labelled for CTest (ctest -L unit, -L cli) and prefixed with
# the library (ctest -R "^cooker\.").
add_executable(slf_runtime_tests
  runtime/concentric_map_test.cpp
  runtime/tangent_frame_test.cpp
  runtime/ycbcr_test.cpp
  runtime/sh_basis_test.cpp
  runtime/encoded_plane_test.cpp
  runtime/lod_test.cpp
)
target_link_libraries(slf_runtime_tests PRIVATE slf::runtime GTest::gtest_main)
slf_target_defaults(slf_runtime_tests)
target_compile_options(slf_runtime_tests PRIVATE -Wno-conversion)
gtest_discover_tests(slf_runtime_tests TEST_PREFIX "runtime." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(slf_cooker_tests
  cooker/random_test.cpp
  cooker/kmeans_test.cpp
  cooker/encode_plane_test.cpp
  cooker/metrics_test.cpp
  cooker/synthetic_fig4_test.cpp
  cooker/npy_io_test.cpp
  cooker/evaluation_test.cpp
  cooker/codecs/codec_contract_test.cpp
  cooker/codecs/ceob_test.cpp
  cooker/codecs/cpca_test.cpp
  cooker/codecs/sh_test.cpp
  cooker/codecs/ksvd_test.cpp
  cooker/codecs/degenerate_cluster_test.cpp
)
target_link_libraries(slf_cooker_tests PRIVATE slf::cooker TBB::tbb GTest::gtest_main)
slf_target_defaults(slf_cooker_tests)
target_compile_options(slf_cooker_tests PRIVATE -Wno-conversion -Wno-shadow)
add_subdirectory(cooker/import)
# After both test executables: the format tests add sources to each.
add_subdirectory(runtime/format)
add_subdirectory(cooker/bake)
add_subdirectory(cooker/place)
add_subdirectory(cooker/slfbake)
add_subdirectory(cooker/render)
add_subdirectory(cooker/pipeline)
add_subdirectory(cooker/cook)
add_subdirectory(cmake)
gtest_discover_tests(slf_cooker_tests TEST_PREFIX "cooker." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The CLI end to end, on a reduced sweep (the full Figure 4 sweep is scripts/run's job).
add_test(NAME slf_eval_cli COMMAND ${CMAKE_COMMAND}
  -DSLF_EVAL=$<TARGET_FILE:slf-eval> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/slf_eval_cli
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cooker/slf_eval_cli_test.cmake)
set_tests_properties(slf_eval_cli PROPERTIES LABELS cli)

add_subdirectory(fuzz)
