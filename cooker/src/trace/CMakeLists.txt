# SPDX-License-Identifier: Apache-2.0
# The path tracer (docs/bake.md): BSDFs, the Embree scene, lights, the path tracer and the
# shared microfacet math. Embree 3 from Debian (libembree-dev); its CMake package names the
# target `embree`.

set(SLF_TRACE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/bsdf.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/embree_scene.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/lights.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/microfacet.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/path_tracer.cpp
)
target_sources(slf_cooker PRIVATE ${SLF_TRACE_SOURCES})
target_link_libraries(slf_cooker PRIVATE embree)
# No Eigen here: the project's full warning set.
set_source_files_properties(${SLF_TRACE_SOURCES} TARGET_DIRECTORY slf_cooker
  PROPERTIES COMPILE_OPTIONS "-Wshadow;-Wconversion")
