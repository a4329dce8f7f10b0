// SPDX-License-Identifier: Apache-2.0
// Writing rendered images: linear radiance as PFM or OpenEXR (the ground truth for
// image-space PSNR), tone-mapped 8-bit sRGB as PNG (for looking at). Every writer goes
// through a temporary file in the target folder and renames it into place, so a failed write
// leaves an existing file untouched.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/vec3.hpp>

namespace slf::cook {

// Linear RGB radiance, width x height, row 0 at the top.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> pixels; // width * height

  glm::vec3& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; }
  const glm::vec3& at(int x, int y) const {
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
};

enum class ImageFormat { pfm, exr, png };

// The format named by the path's extension (.pfm, .exr, .png, case-insensitive); throws
// std::invalid_argument naming the path for anything else.
ImageFormat image_format_for(const std::filesystem::path& path);

// Writes `image` in `format`. PNG: each channel times 2^exposure, clamped to [0, 1] and
// sRGB-encoded (IEC 61966-2-1); PFM and EXR store linear float radiance (EXR as 32-bit
// float RGB). Throws std::runtime_error naming the path on any failure.
void write_image(const std::filesystem::path& path, const RgbImage& image, ImageFormat format, float exposure = 0.0f);

// What write_image stores in a PNG, in memory: each channel times 2^exposure, clamped and
// sRGB-encoded, `channels` (3 or 4; alpha 255) bytes per pixel, row 0 first. The editor shows
// its views through it, so the window and the screenshot agree.
std::vector<std::uint8_t> tone_map_srgb8(const RgbImage& image, float exposure, int channels);
// The inverse of the sRGB encoding (IEC 61966-2-1) for one value in [0, 1].
float srgb_decode(float encoded);
// Reads a PFM written by write_image (for tests and image comparisons). Throws
// std::runtime_error naming the path for anything malformed; never reads past the file.
RgbImage read_pfm(const std::filesystem::path& path);

} // namespace slf::cook
