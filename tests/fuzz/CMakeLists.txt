# SPDX-License-Identifier: Apache-2.0
# libFuzzer target for the .slf reader (slf_reader_fuzz.cpp), built from the reader's sources
# with -fsanitize=fuzzer,address,undefined. libFuzzer needs clang: with a clang build it is an
# ordinary target; with g++ (the default) a custom command compiles it with Debian's clang++,
# and without clang++ it is skipped. CTest label `fuzz`: fuzz.seeds writes the seed corpus
# (the golden files and variants, from slf_runtime_tests), fuzz.reader runs for a bounded time.
set(SLF_FUZZ_SOURCES
  ${PROJECT_SOURCE_DIR}/tests/fuzz/slf_reader_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/format/slf_format.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/format/slf_diagnostics.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/format/slf_file.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/format/object_loader.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/format/validate_file.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/core/encoded_plane.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/core/method.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/math/sh_basis.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/math/concentric_map.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/decode/decode.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/decode/ceob_decode.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/decode/cpca_decode.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/decode/sh_decode.cpp
  ${PROJECT_SOURCE_DIR}/runtime/src/decode/ksvd_decode.cpp
)
set(SLF_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
set(SLF_FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/corpus)

if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(slf_reader_fuzz ${SLF_FUZZ_SOURCES})
  target_include_directories(slf_reader_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/runtime/include)
  target_compile_features(slf_reader_fuzz PRIVATE cxx_std_20)
  target_compile_options(slf_reader_fuzz PRIVATE ${SLF_FUZZ_FLAGS} -g -O1)
  target_link_options(slf_reader_fuzz PRIVATE ${SLF_FUZZ_FLAGS})
  target_link_libraries(slf_reader_fuzz PRIVATE glm::glm fmt::fmt PkgConfig::slf_zstd PkgConfig::slf_xxhash)
  set(SLF_FUZZ_BINARY $<TARGET_FILE:slf_reader_fuzz>)
else()
  find_program(SLF_CLANGXX NAMES clang++ clang++-14)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND NOT SLF_CLANGXX)
  message(STATUS "slf_reader_fuzz: no clang++, fuzz target skipped")
elseif(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(SLF_FUZZ_BINARY ${CMAKE_CURRENT_BINARY_DIR}/slf_reader_fuzz)
  file(GLOB SLF_FUZZ_HEADERS ${PROJECT_SOURCE_DIR}/runtime/include/slf/*/*.h ${PROJECT_SOURCE_DIR}/runtime/src/decode/*.h ${PROJECT_SOURCE_DIR}/runtime/src/format/*.h)
  # fmt header-only: no link against a library built by another compiler.
  add_custom_command(
    OUTPUT ${SLF_FUZZ_BINARY}
    COMMAND ${SLF_CLANGXX} -std=c++20 -g -O1 ${SLF_FUZZ_FLAGS} -DFMT_HEADER_ONLY
            -I${PROJECT_SOURCE_DIR}/runtime/include ${SLF_FUZZ_SOURCES}
            "$<TARGET_PROPERTY:PkgConfig::slf_zstd,INTERFACE_LINK_LIBRARIES>"
            "$<TARGET_PROPERTY:PkgConfig::slf_xxhash,INTERFACE_LINK_LIBRARIES>"
            -o ${SLF_FUZZ_BINARY}
    DEPENDS ${SLF_FUZZ_SOURCES} ${SLF_FUZZ_HEADERS}
    COMMAND_EXPAND_LISTS
    COMMENT "Building the .slf reader fuzzer with clang++"
    VERBATIM)
  add_custom_target(slf_reader_fuzzer ALL DEPENDS ${SLF_FUZZ_BINARY}) # not the file's name: Ninja forbids it
endif()

if(SLF_FUZZ_BINARY)
add_test(NAME fuzz.seeds COMMAND slf_runtime_tests --gtest_also_run_disabled_tests --gtest_filter=SlfFuzzSeeds.*)
set_tests_properties(fuzz.seeds PROPERTIES LABELS fuzz ENVIRONMENT SLF_FUZZ_CORPUS=${SLF_FUZZ_CORPUS}
                     FIXTURES_SETUP slf_fuzz_corpus)
add_test(NAME fuzz.reader COMMAND ${SLF_FUZZ_BINARY} -max_total_time=15 -rss_limit_mb=1024 -timeout=10
                                  -print_final_stats=1 ${SLF_FUZZ_CORPUS})
set_tests_properties(fuzz.reader PROPERTIES LABELS fuzz FIXTURES_REQUIRED slf_fuzz_corpus TIMEOUT 120)
endif()
