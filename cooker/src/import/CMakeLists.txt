# glTF import (docs/import.md): tinygltf for the JSON and data URIs, Draco for
# KHR_draco_mesh_compression, stb_image for PNG/JPEG/HDR. All three are Debian packages found
# through pkg-config (scripts/install-deps).
find_package(PkgConfig REQUIRED)
pkg_check_modules(DRACO REQUIRED IMPORTED_TARGET draco)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# tinygltf is header-only for us: tinygltf_impl.cpp compiles the implementation with our own
# configuration (tinygltf_config.h), so Debian's libtinygltf.so (built with its defaults, and
# its own file access and image decoding) is deliberately not linked.
pkg_check_modules(TINYGLTF REQUIRED tinygltf)
find_package(nlohmann_json 3 REQUIRED)

# Its own library, slf_import, which slf_cooker links: the GL viewer loads cooked scenes with
# exactly the importer the bake used (the same triangles, normals and tangents), without the
# rest of the cooker.
add_library(slf_import STATIC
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
add_library(slf::import ALIAS slf_import)
target_include_directories(slf_import PUBLIC ${PROJECT_SOURCE_DIR}/cooker/include)
target_include_directories(slf_import SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIRS})
target_link_libraries(slf_import PUBLIC slf::runtime PRIVATE PkgConfig::DRACO PkgConfig::STB nlohmann_json::nlohmann_json fmt::fmt)
slf_target_defaults(slf_import)
target_link_libraries(slf_cooker PUBLIC slf_import)
# Third-party implementation code: its warnings are not ours to fix.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")
