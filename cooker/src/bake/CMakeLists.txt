# SPDX-License-Identifier: Apache-2.0
# The SLF bake (docs/bake.md, "The SLF bake"): HRDFs of sample points into a RawSlf, and the
# RawSlf cache. xxHash is the imported target runtime/CMakeLists.txt creates (GLOBAL).
set(SLF_BAKE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/slf_bake.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/point_estimators.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/raw_slf_cache.cpp
)
target_sources(slf_cooker PRIVATE ${SLF_BAKE_SOURCES})
target_link_libraries(slf_cooker PRIVATE PkgConfig::slf_xxhash)
# No Eigen here: the project's full warning set.
set_source_files_properties(${SLF_BAKE_SOURCES} TARGET_DIRECTORY slf_cooker
  PROPERTIES COMPILE_OPTIONS "-Wshadow;-Wconversion")
