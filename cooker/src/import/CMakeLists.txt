# SPDX-License-Identifier: Apache-2.0
# glTF import (docs/import.md): tinygltf for the JSON and data URIs, Draco for
# KHR_draco_mesh_compression, stb_image for PNG/JPEG/HDR. All three are Debian packages found
# through pkg-config (cmake/slf_dependencies.cmake).
# tinygltf is header-only for us: tinygltf_impl.cpp compiles the implementation with our own
# configuration (tinygltf_config.h), so Debian's libtinygltf.so (built with its defaults, and
# its own file access and image decoding) is deliberately not linked.

# Its own library, slf_import, which slf_cooker links: the GL viewer loads cooked scenes with
# exactly the importer the bake used (the same triangles, normals and tangents), without the
# rest of the cooker.
add_library(slf_import
  ${CMAKE_CURRENT_SOURCE_DIR}/camera.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gltf_import.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/import_materials.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/import_primitives.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/import_nodes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/import_lights.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gltf_document.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/safe_files.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/accessor_read.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/draco_decode.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/image_decode.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh_build.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tinygltf_impl.cpp
)
add_library(slfkit::import ALIAS slf_import)
target_include_directories(slf_import PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cooker/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(slf_import PROPERTIES EXPORT_NAME import)
target_include_directories(slf_import SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIRS})
# libstb before libdraco: Debian's libdraco.so.7 also exports a (different, older) copy of
# stb_image's stbi_* functions, and the first library on the link line is the one the dynamic
# linker binds them to.
target_link_libraries(slf_import PUBLIC slfkit::runtime PRIVATE PkgConfig::slf_stb PkgConfig::slf_draco nlohmann_json::nlohmann_json fmt::fmt)
slf_target_defaults(slf_import)
target_link_libraries(slf_cooker PUBLIC slf_import)
# Third-party implementation code: its warnings are not ours to fix.
# -fvisibility=hidden: in a shared build, tinygltf's symbols stay inside
# libslf_import, so an engine that compiles its own tinygltf gets no clash.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w;-fvisibility=hidden")
