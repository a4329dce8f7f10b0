# SPDX-License-Identifier: Apache-2.0
include(GoogleTest)

# One test executable per library, labelled for CTest (ctest -L unit, -L cli) and prefixed with
# the library (ctest -R "^cooker\."). The folders mirror the sources: tests/runtime/<folder>
# tests runtime/src/<folder>, tests/cooker/<stage> tests cooker/src/<stage>. Helpers are
# included from this folder (#include "cooker/test_data.h").
add_executable(slf_runtime_tests
  runtime/core/encoded_plane_test.cpp
  runtime/core/lod_test.cpp
  runtime/core/method_test.cpp
  runtime/math/concentric_map_test.cpp
  runtime/math/tangent_frame_test.cpp
  runtime/math/ycbcr_test.cpp
  runtime/math/sh_basis_test.cpp
)
target_include_directories(slf_runtime_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slf_runtime_tests PRIVATE slfkit::runtime GTest::gtest_main)
slf_target_defaults(slf_runtime_tests)
target_compile_options(slf_runtime_tests PRIVATE -Wno-conversion)

add_executable(slf_cooker_tests
  cooker/common/random_test.cpp
  cooker/common/cache_folder_test.cpp
  cooker/cluster/kmeans_test.cpp
  cooker/encode/encode_plane_test.cpp
  cooker/encode/codecs/codec_contract_test.cpp
  cooker/encode/codecs/degenerate_cluster_test.cpp
  cooker/encode/codecs/ceob_test.cpp
  cooker/encode/codecs/ceob_anneal_file_test.cpp
  cooker/encode/codecs/singular_bases_test.cpp
  cooker/encode/codecs/cpca_test.cpp
  cooker/encode/codecs/sh_test.cpp
  cooker/encode/codecs/ksvd_test.cpp
  cooker/measure/metrics_test.cpp
  cooker/eval/synthetic_fig4_test.cpp
  cooker/eval/npy_io_test.cpp
  cooker/eval/evaluation_test.cpp
  cooker/eval/quality_pin_test.cpp
)
target_include_directories(slf_cooker_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slf_cooker_tests PRIVATE slfkit::cooker TBB::tbb GTest::gtest_main)
target_compile_definitions(slf_cooker_tests PRIVATE SLF_QUALITY_TABLE="${CMAKE_CURRENT_SOURCE_DIR}/data/quality_table.csv")
slf_target_defaults(slf_cooker_tests)
target_compile_options(slf_cooker_tests PRIVATE -Wno-conversion -Wno-shadow)

# Folders with their own data, dependencies or CLI tests. runtime/format adds to both
# executables, so it comes after them.
add_subdirectory(runtime/format)
add_subdirectory(runtime/gl)
add_subdirectory(editor)
foreach(stage import place trace bake write pipeline render cook)
  add_subdirectory(cooker/${stage})
endforeach()
add_subdirectory(cmake)
add_subdirectory(content)
gtest_discover_tests(slf_runtime_tests TEST_PREFIX "runtime." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
gtest_discover_tests(slf_cooker_tests TEST_PREFIX "cooker." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The CLI end to end, on a reduced sweep (the full Figure 4 sweep is scripts/run-fig4's job).
add_test(NAME slf_eval_cli COMMAND ${CMAKE_COMMAND}
  -DSLF_EVAL=$<TARGET_FILE:slf-eval> -DSLF_COOK=$<TARGET_FILE:slf-cook> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/slf_eval_cli
  -DSCENE=${PROJECT_SOURCE_DIR}/content/fig4_sphere/fig4_alpha_0_05.gltf
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cooker/eval/slf_eval_cli_test.cmake)
set_tests_properties(slf_eval_cli PROPERTIES LABELS cli)

# scripts/reproduce (docs/results.md's data, plots and pictures) at toy sizes, so the one command
# that regenerates the results pages keeps working.
add_test(NAME reproduce.quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/reproduce_quick_test.sh
  ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/reproduce_quick)
set_tests_properties(reproduce.quick PROPERTIES LABELS "cli;gl" TIMEOUT 300)

# Quality pinned by a checked-in table (cooker/eval/quality_pin_test.cpp; scripts/pin-quality
# regenerates it).
add_test(NAME quality.sweep COMMAND slf_cooker_tests --gtest_also_run_disabled_tests --gtest_filter=QualityPin.*)
set_tests_properties(quality.sweep PROPERTIES LABELS quality TIMEOUT 300)

# libFuzzer targets: only in a clang build with SLF_FUZZ (scripts/test-sanitize).
add_subdirectory(fuzz)

# The installed package: cmake --install into a temporary prefix, then tests/consumer built
# against it alone (find_package, slf_cook_assets, pkg-config).
if(CMAKE_GENERATOR MATCHES "Ninja")
  add_test(NAME package.consumer COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCXX=${CMAKE_CXX_COMPILER}
    -DNINJA=${CMAKE_MAKE_PROGRAM} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/consumer_test.cmake)
  set_tests_properties(package.consumer PROPERTIES LABELS "cli;package" TIMEOUT 600)
endif()
