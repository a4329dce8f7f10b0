# glTF import tests (suites Gltf*). The sample models live in the shared data folder beside
# the repository (../shared, in CI too); tests that need them skip when it is missing.
target_sources(slf_cooker_tests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/gltf_samples_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gltf_geometry_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gltf_hostile_test.cpp
)
target_compile_definitions(slf_cooker_tests PRIVATE
  SLF_GLTF_SAMPLES="${CMAKE_SOURCE_DIR}/../shared/data/gltf-samples")
