# SPDX-License-Identifier: Apache-2.0
# Sample placement (docs/bake.md, "Sample placement"): texel grids in lightmap UV sets, or one
# HRDF per vertex.
set(SLF_PLACE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/placement.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/texel_raster.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/uv_geometry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/uv_overlap.cpp
)
target_sources(slf_cooker PRIVATE ${SLF_PLACE_SOURCES})
# slf_cooker turns -Wshadow and -Wconversion off for Eigen's sake; these files use no Eigen, so
# they keep the project's full warning set.
set_source_files_properties(${SLF_PLACE_SOURCES} TARGET_DIRECTORY slf_cooker
  PROPERTIES COMPILE_OPTIONS "-Wshadow;-Wconversion")
