# SPDX-License-Identifier: Apache-2.0
# glTF import tests (suites Gltf*). The third-party sample models are in the repository
# (tests/data/gltf-samples, with their licences), so every test runs from a fresh clone.
target_sources(slf_cooker_tests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/gltf_samples_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gltf_geometry_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gltf_hostile_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/camera_test.cpp
)
target_compile_definitions(slf_cooker_tests PRIVATE
  SLF_GLTF_SAMPLES="${PROJECT_SOURCE_DIR}/tests/data/gltf-samples"
  SLF_FUZZ_REGRESSIONS="${PROJECT_SOURCE_DIR}/tests/fuzz/regressions")
