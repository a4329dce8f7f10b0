# SPDX-License-Identifier: Apache-2.0
# slf_cooker: everything between a scene and an encoded asset. Links the runtime for the
# shared types and reference decoders; never the other way round. One folder per stage of the
# data flow (docs/architecture.md), include/slf/cook/<stage>/ mirroring src/<stage>/:
#   import   glTF -> Scene                      place    Scene -> sample points per object
#   trace    the Embree path tracer, BSDFs, lights and the shared microfacet math
#   bake     sample points -> RawSlf (the SLF bake) and its cache
#   cluster  K-Means++ / k-medians under L1     encode   the codecs and per-plane/object encoding
#   measure  quality metrics and LOD levels     write    the .slf writer and atomic files
#   cook     the whole pipeline (cook_scene), its config, report and cooked glTF
#   render   path-traced reference views        eval     the research harness: the synthetic
#   common   the portable RNG                            Figure 4 sphere, .npy input, the sweep
add_library(slf_cooker)
add_library(slfkit::cooker ALIAS slf_cooker)
target_include_directories(slf_cooker PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(slf_cooker PROPERTIES EXPORT_NAME cooker)
target_link_libraries(slf_cooker PUBLIC slfkit::runtime Eigen3::Eigen PRIVATE TBB::tbb fmt::fmt)
slf_target_defaults(slf_cooker)
# Eigen's headers trip -Wconversion/-Wshadow; they are a dependency, not our code. Folders
# whose files use no Eigen turn them back on for those files.
target_compile_options(slf_cooker PRIVATE -Wno-conversion -Wno-shadow)

foreach(stage common import place trace bake cluster encode measure write cook render eval)
  add_subdirectory(src/${stage})
endforeach()

add_subdirectory(tools)
