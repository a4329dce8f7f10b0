// SPDX-License-Identifier: Apache-2.0
// libFuzzer target for image decoding (textures: PNG and JPEG; environments: Radiance .hdr),
// stb_image behind our format and dimension checks: any bytes give an image within the limits
// or a std::runtime_error, never a crash, a sanitizer report or a decode larger than the
// header's checked dimensions.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <stdexcept>
#include <vector>

#include "image_decode.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const unsigned char> bytes(data, size);
  const slf::cook::import::ImageLimits limits{.max_width = 2048, .max_height = 2048, .max_pixels = 1u << 20};
  try {
    slf::cook::Image image;
    slf::cook::import::decode_texture(bytes, limits, image);
    if (image.width < 1 || image.height < 1 || image.width > limits.max_width || image.height > limits.max_height ||
        image.rgba.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4u)
      std::abort();
  } catch (const std::runtime_error&) {
  }
  try {
    int width = 0, height = 0;
    std::vector<float> rgb;
    slf::cook::import::decode_hdr(bytes, limits, width, height, rgb);
    if (rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3u) std::abort();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
