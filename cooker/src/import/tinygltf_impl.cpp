// SPDX-License-Identifier: Apache-2.0
// The one translation unit that compiles tinygltf's implementation (JSON parsing into
// tinygltf::Model, base64 data URIs, GLB chunk extraction), configured in tinygltf_config.h.
// Built with warnings off (CMakeLists.txt): it is third-party code.
// tiny_gltf.h 2.7.0 includes <fstream> only without TINYGLTF_NO_FS, yet its (unused) file
// writers need std::ofstream in any configuration.
#include <fstream>

#define TINYGLTF_IMPLEMENTATION
#include "tinygltf_config.h"
