// SPDX-License-Identifier: Apache-2.0
// Bounds-checked reading of glTF accessors (plain, strided, sparse, normalized integers) from
// a tinygltf::Model whose buffers hold the real bytes. Nothing is read before the whole range
// byteOffset + stride * count has been checked against its bufferView, and the bufferView
// against its buffer.
//
// Throws std::runtime_error starting with "accessor N: " (the caller prefixes the file and
// the primitive).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "tinygltf_config.h"

namespace slf::cook::import {

// The bytes of bufferView `index`, checked to lie inside its buffer.
std::span<const unsigned char> buffer_view_bytes(const tinygltf::Model& model, int index);

// Accessor `index` as count * components floats, row by row. `allowed_components` lists the
// accepted component counts of the accessor's type (e.g. {3} for POSITION, {3, 4} for
// COLOR_0); the result has the accessor's own count. Normalized integers map to [0, 1] or
// [-1, 1] as the glTF spec says (signed: max(c / (2^(b-1) - 1), -1)); other integers convert
// exactly. `max_count` caps the element count.
struct FloatAccessor {
  std::size_t count = 0;
  int components = 0;
  std::vector<float> values;
};
FloatAccessor read_floats(const tinygltf::Model& model, int index, std::span<const int> allowed_components,
                          std::size_t max_count);

// Accessor `index` as indices: SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT.
std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index, std::size_t max_count);

} // namespace slf::cook::import
