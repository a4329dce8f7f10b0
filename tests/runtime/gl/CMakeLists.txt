# SPDX-License-Identifier: Apache-2.0
# Tests of the GPU runtime (slf_runtime_gl). The GL ones render headless through EGL on Mesa's
# llvmpipe in CI (install-deps installs it); they may skip only where no OpenGL 4.5 core
# context can be made, and scripts/check-skips fails CI then. Shader compile checks need no GL.
find_program(SLF_GLSLANG_VALIDATOR glslangValidator REQUIRED)
add_executable(slf_runtime_gl_tests
  shader_compile_test.cpp
  gpu_decode_test.cpp
  scene_render_test.cpp
  image_psnr_test.cpp
)
target_include_directories(slf_runtime_gl_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(slf_runtime_gl_tests PRIVATE slfkit::runtime_gl slfkit::view slfkit::cooker nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(slf_runtime_gl_tests PRIVATE SLF_GLSLANG="${SLF_GLSLANG_VALIDATOR}"
  SLF_GLTF_SAMPLES="${PROJECT_SOURCE_DIR}/tests/data/gltf-samples"
  SLF_IMAGE_PSNR_TABLE="${PROJECT_SOURCE_DIR}/tests/data/image_psnr_table.csv")
slf_target_defaults(slf_runtime_gl_tests)
target_compile_options(slf_runtime_gl_tests PRIVATE -Wno-conversion -Wno-shadow)
gtest_discover_tests(slf_runtime_gl_tests TEST_PREFIX "runtime.gl." PROPERTIES LABELS "unit;gl" DISCOVERY_TIMEOUT 60)

add_test(NAME slf_view_cli COMMAND ${CMAKE_COMMAND}
  -DSLF_VIEW=$<TARGET_FILE:slf-view> -DSLF_COOK=$<TARGET_FILE:slf-cook> -DSLF_RENDER=$<TARGET_FILE:slf-render>
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/slf_view_cli -DSAMPLES=${PROJECT_SOURCE_DIR}/tests/data/gltf-samples
  -P ${CMAKE_CURRENT_SOURCE_DIR}/slf_view_cli_test.cmake)
set_tests_properties(slf_view_cli PROPERTIES LABELS "cli;gl")
