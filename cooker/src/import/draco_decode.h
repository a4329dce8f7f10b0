// SPDX-License-Identifier: Apache-2.0
// KHR_draco_mesh_compression: decoding a primitive's Draco bufferView with the Draco library
// (Debian's libdraco 1.5.5) into plain arrays, checked against the caps and index ranges.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tinygltf_config.h"

namespace slf::cook::import {

struct DracoAttribute {
  int components = 0;
  std::vector<float> values; // num_points * components, normalized integers already mapped
};

struct DracoPrimitive {
  std::size_t num_points = 0;
  std::vector<std::uint32_t> indices;             // 3 per face, each < num_points
  std::map<std::string, DracoAttribute> attributes; // by glTF semantic ("POSITION", ...)
};

// `extension` is the primitive's KHR_draco_mesh_compression object, `primitive` the glTF
// primitive (its accessors give each attribute's component count). Throws std::runtime_error
// ("KHR_draco_mesh_compression: ...") on a malformed extension, an out-of-range bufferView, a
// failed decode, a missing attribute id, or counts over the caps.
DracoPrimitive decode_draco(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                            const tinygltf::Value& extension, std::size_t max_points, std::size_t max_indices);

} // namespace slf::cook::import
