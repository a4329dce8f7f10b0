// SPDX-License-Identifier: Apache-2.0
// The one way the importer includes tiny_gltf.h, so that every translation unit sees the same
// configuration (the macros change inline member initialisers of tinygltf::TinyGLTF):
// - TINYGLTF_NO_FS: tinygltf gets no file system of its own; it can read only what the
//   importer's callbacks hand it (gltf_document.cpp), i.e. files already approved as inside
//   the scene folder.
// - TINYGLTF_NO_STB_IMAGE(_WRITE): images are decoded by image_decode.cpp, after their
//   format and dimensions are checked, not by tinygltf.
// - No TINYGLTF_ENABLE_DRACO: tinygltf 2.7.0's Draco path indexes bufferViews and buffers
//   without range checks, dereferences a missing Draco attribute, and copies Draco's stride
//   into the accessor's bufferView whatever the accessor's component type; draco_decode.cpp
//   decodes KHR_draco_mesh_compression with the Draco library instead.
#pragma once

#define TINYGLTF_NO_FS
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include <tiny_gltf.h>
