// SPDX-License-Identifier: Apache-2.0
// Loading the glTF document: the file's bytes (JSON or GLB) into a tinygltf::Model, with every
// external file approved beforehand (safe_files.h) and read through the importer's budget.
//
// Before tinygltf sees the JSON, a pre-scan with nlohmann::json checks the nesting depth
// (tinygltf converts extras recursively), the asset version, extensionsRequired, and resolves
// every buffer and image URI; tinygltf's file callbacks then serve exactly those files and
// nothing else. Images are not decoded here: URI images keep their encoded bytes
// (Image::as_is), bufferView images stay unread until their range is checked.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "slf/cook/import/gltf_import.h"
#include "safe_files.h"
#include "tinygltf_config.h"

namespace slf::cook::import {

// The glTF extensions the importer implements; any other in extensionsRequired is an error,
// any other in extensionsUsed a warning.
inline constexpr const char* kSupportedExtensions[] = {
    "KHR_draco_mesh_compression", "KHR_lights_punctual",  "KHR_materials_emissive_strength",
    "KHR_materials_ior",          "KHR_materials_specular", "KHR_mesh_quantization",
};
bool extension_supported(const std::string& name);

// Parses `bytes` (the content of a scene file whose canonical folder is `folder`): as GLB when
// they start with the GLB magic or `glb_name` says the file is called *.glb (so that a .glb
// with a damaged header is reported as such, not as invalid JSON), else as JSON. Throws
// std::runtime_error with a message (without the file name) on any failure; appends warnings.
tinygltf::Model load_document(std::span<const unsigned char> bytes, bool glb_name, const std::filesystem::path& folder,
                              const ImportOptions& options, FileBudget& budget,
                              std::vector<ImportWarning>& warnings);

} // namespace slf::cook::import
