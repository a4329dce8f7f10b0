// SPDX-License-Identifier: Apache-2.0
// Decoding texture images (PNG and JPEG only) and lat-long environment maps (Radiance .hdr)
// with stb_image (Debian's libstb), after checking the format from the magic bytes and the
// dimensions from the header, so a hostile header cannot ask for a huge allocation.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "slf/cook/import/scene.h"

namespace slf::cook::import {

struct ImageLimits {
  int max_width = 16384;
  int max_height = 16384;
  std::uint64_t max_pixels = std::uint64_t{1} << 26;
};

// PNG or JPEG bytes into `out` (RGBA8). Throws std::runtime_error saying what is wrong: not
// PNG/JPEG (with the format it looks like), dimensions over the limits, a decode failure.
void decode_texture(std::span<const unsigned char> bytes, const ImageLimits& limits, Image& out);

// A Radiance .hdr (RGBE) into width, height and linear RGB floats, with the same limits.
void decode_hdr(std::span<const unsigned char> bytes, const ImageLimits& limits, int& width, int& height,
                std::vector<float>& rgb);

} // namespace slf::cook::import
