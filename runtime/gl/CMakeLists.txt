# SPDX-License-Identifier: Apache-2.0
# slf_runtime_gl: the GPU half of the runtime (OpenGL 4.5 core through libepoxy): shaders
# embedded from shaders/, GPU resources of cooked objects, streaming, and the material
# programs. A separate target, so slf_runtime keeps building and testing with no GL at all.

set(SLF_SHADER_DIR ${PROJECT_SOURCE_DIR}/shaders)
file(GLOB_RECURSE SLF_SHADER_FILES CONFIGURE_DEPENDS ${SLF_SHADER_DIR}/*.glsl ${SLF_SHADER_DIR}/*.vert
     ${SLF_SHADER_DIR}/*.frag ${SLF_SHADER_DIR}/*.comp ${SLF_SHADER_DIR}/*.h)
set(SLF_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/shader_files.cpp)
add_custom_command(
  OUTPUT ${SLF_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${SLF_SHADER_DIR} -DOUTPUT=${SLF_SHADER_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${SLF_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding the shaders")

add_library(slf_runtime_gl
  src/shader_library.cpp
  src/program.cpp
  src/headless_context.cpp
  src/gpu_object.cpp
  src/streamer.cpp
  src/upload_ring.cpp
  src/material.cpp
  ${SLF_SHADER_CPP}
)
add_library(slfkit::runtime_gl ALIAS slf_runtime_gl)
# The shader sources are installed as data (share/slfkit/shaders), and slf_layout.h, which C++
# and GLSL share, is found there too: an engine's own material shaders #include the same files.
target_include_directories(slf_runtime_gl PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include;${SLF_SHADER_DIR}>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR};${CMAKE_INSTALL_DATADIR}/slfkit/shaders>")
set_target_properties(slf_runtime_gl PROPERTIES EXPORT_NAME runtime_gl)
target_link_libraries(slf_runtime_gl PUBLIC slfkit::runtime PkgConfig::slf_epoxy PRIVATE PkgConfig::slf_egl fmt::fmt)
slf_target_defaults(slf_runtime_gl)

add_subdirectory(view)
add_subdirectory(tools)
