# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets for every parser of outside data (docs/reliability.md):
#   slf_reader_fuzz       the .slf reader and validator, and the decoders behind them
#   gltf_import_fuzz      the glTF import path: tinygltf, GLB chunks, data URIs, the URI
#                         resolver and its confinement, Draco, accessors, stb_image
#   cook_config_fuzz      the JSON cook config
#   npy_fuzz              the .npy HRDF reader
#   image_decode_fuzz     PNG/JPEG textures and Radiance .hdr environments
# libFuzzer needs clang: these are built by the sanitizer build (scripts/test-sanitize:
# CXX=clang++, SLF_SANITIZE=address,undefined, SLF_FUZZ=ON), where the parsers are compiled
# with coverage instrumentation (-fsanitize=fuzzer-no-link) and each target links libFuzzer.
# CTest label `fuzz`: each runs for SLF_FUZZ_SECONDS from its seeds (content/ and
# tests/data/gltf-samples, tests/fuzz/seeds, and for the reader the golden files that
# fuzz.seeds writes); scripts/fuzz runs them for longer. A crash becomes a failing test, and its
# input a regression file in tests/fuzz/regressions/<target>/, which every run replays first.
set(SLF_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz.* test runs")

if(NOT SLF_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SLF_FUZZ needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++ (scripts/test-sanitize)")
endif()

# The seed corpus of fuzz.slf_reader_fuzz: the golden .slf files and variants, written by
# slf_runtime_tests.
set(SLF_FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME fuzz.seeds COMMAND slf_runtime_tests --gtest_also_run_disabled_tests --gtest_filter=SlfFuzzSeeds.*)
set_tests_properties(fuzz.seeds PROPERTIES LABELS fuzz ENVIRONMENT SLF_FUZZ_CORPUS=${SLF_FUZZ_CORPUS}/slf_reader_fuzz.seeds
                     FIXTURES_SETUP slf_fuzz_corpus)

# Coverage for libFuzzer in the parsers, not in the codecs and the bake (they see no outside
# bytes, and instrumenting them only slows every other test of this build).
set(_slf_cov -fsanitize=fuzzer-no-link)
target_compile_options(slf_runtime PRIVATE ${_slf_cov})
target_compile_options(slf_import PRIVATE ${_slf_cov})
set_property(SOURCE ${PROJECT_SOURCE_DIR}/cooker/src/cook/cook_config.cpp ${PROJECT_SOURCE_DIR}/cooker/src/eval/npy_io.cpp
             TARGET_DIRECTORY slf_cooker APPEND PROPERTY COMPILE_OPTIONS ${_slf_cov})

# slf_add_fuzzer(<name> LIBS <targets>... SEEDS <files or folders>... [FIXTURE <fixture>])
function(slf_add_fuzzer name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "FIXTURE" "LIBS;SEEDS;INCLUDES")
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${arg_LIBS})
  target_include_directories(${name} PRIVATE ${arg_INCLUDES})
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  # Seeds are gathered at configure time into one folder (flat names) so that libFuzzer reads
  # exactly them; the corpus it grows is a separate folder, kept between runs of this build.
  set(seed_dir ${SLF_FUZZ_CORPUS}/${name}.seeds)
  file(REMOVE_RECURSE ${seed_dir})
  file(MAKE_DIRECTORY ${seed_dir} ${SLF_FUZZ_CORPUS}/${name})
  foreach(seed ${arg_SEEDS})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${seed})
    string(REPLACE "/" "_" flat "${rel}")
    configure_file(${seed} ${seed_dir}/${flat} COPYONLY)
  endforeach()
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  add_test(NAME fuzz.${name} COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}> -DSECONDS=${SLF_FUZZ_SECONDS}
    -DCORPUS=${SLF_FUZZ_CORPUS}/${name} -DSEEDS=${seed_dir} -DREGRESSIONS=${regressions}
    -DARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
  if(arg_FIXTURE)
    set_tests_properties(fuzz.${name} PROPERTIES FIXTURES_REQUIRED ${arg_FIXTURE})
  endif()
endfunction()

set(_samples ${PROJECT_SOURCE_DIR}/tests/data/gltf-samples)
file(GLOB_RECURSE _gltf_seeds ${_samples}/*.gltf ${_samples}/*.glb)
file(GLOB _content_seeds ${PROJECT_SOURCE_DIR}/content/*/*.gltf)
list(APPEND _gltf_seeds ${_content_seeds})
file(GLOB _config_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/config/*.json)
list(APPEND _config_seeds ${PROJECT_SOURCE_DIR}/content/cornell_metals/cook.json ${PROJECT_SOURCE_DIR}/examples/cook_assets/cook.json)
file(GLOB _npy_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/npy/*.npy)
file(GLOB _image_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/image/*)
list(APPEND _image_seeds ${_samples}/BoxTextured/glTF/CesiumLogoFlat.png ${_samples}/Cube/glTF/Cube_MetallicRoughness.png
     ${_samples}/EmissiveStrengthTest/glTF/PlainGrid.png ${_samples}/TextureCoordinateTest/glTF/TextureCoordinateTemplate.png)

slf_add_fuzzer(slf_reader_fuzz LIBS slfkit::runtime FIXTURE slf_fuzz_corpus)
slf_add_fuzzer(gltf_import_fuzz LIBS slfkit::import SEEDS ${_gltf_seeds})
slf_add_fuzzer(cook_config_fuzz LIBS slfkit::cooker SEEDS ${_config_seeds})
slf_add_fuzzer(npy_fuzz LIBS slfkit::cooker SEEDS ${_npy_seeds})
slf_add_fuzzer(image_decode_fuzz LIBS slfkit::import SEEDS ${_image_seeds}
               INCLUDES ${PROJECT_SOURCE_DIR}/cooker/src/import)
