// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/render/image_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <stb_image_write.h>
#include <tinyexr.h>

#include "slf/cook/write/staged_file.h"

namespace slf::cook {
namespace {

[[noreturn]] void fail_write(const std::filesystem::path& path, const std::string& why) {
  throw std::runtime_error(fmt::format("{}: {}", path.string(), why));
}

float srgb_encode(float linear) {
  const float x = std::clamp(linear, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

void write_pfm(const std::filesystem::path& tmp, const std::filesystem::path& path, const RgbImage& image) {
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out) fail_write(path, "cannot open for writing");
  // PFM: "PF", size, scale (negative = little-endian), then rows bottom to top.
  out << "PF\n" << image.width << " " << image.height << "\n-1.0\n";
  for (int y = image.height - 1; y >= 0; --y)
    for (int x = 0; x < image.width; ++x) out.write(reinterpret_cast<const char*>(&image.at(x, y)), sizeof(glm::vec3));
  out.flush();
  if (!out) fail_write(path, "write failed");
}

void write_png(const std::filesystem::path& tmp, const std::filesystem::path& path, const RgbImage& image, float exposure) {
  const std::vector<std::uint8_t> bytes = tone_map_srgb8(image, exposure, 3);
  if (!stbi_write_png(tmp.c_str(), image.width, image.height, 3, bytes.data(), image.width * 3))
    fail_write(path, "PNG encoding or writing failed");
}

void write_exr(const std::filesystem::path& tmp, const std::filesystem::path& path, const RgbImage& image) {
  const char* err = nullptr;
  const int rc = SaveEXR(reinterpret_cast<const float*>(image.pixels.data()), image.width, image.height, 3,
                         /*save_as_fp16=*/0, tmp.c_str(), &err);
  if (rc != TINYEXR_SUCCESS) {
    const std::string why = err ? err : "unknown tinyexr error";
    if (err) FreeEXRErrorMessage(err);
    fail_write(path, "EXR writing failed: " + why);
  }
}

} // namespace

std::vector<std::uint8_t> tone_map_srgb8(const RgbImage& image, float exposure, int channels) {
  const float scale = std::exp2(exposure);
  const auto ch = static_cast<std::size_t>(channels);
  std::vector<std::uint8_t> bytes(image.pixels.size() * ch, 255);
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      bytes[i * ch + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(255.0f * srgb_encode(image.pixels[i][c] * scale)));
  return bytes;
}

float srgb_decode(float encoded) {
  const float x = std::clamp(encoded, 0.0f, 1.0f);
  return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

ImageFormat image_format_for(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".pfm") return ImageFormat::pfm;
  if (ext == ".exr") return ImageFormat::exr;
  if (ext == ".png") return ImageFormat::png;
  throw std::invalid_argument(fmt::format("{}: unknown image format '{}' (use .exr, .pfm or .png)", path.string(), ext));
}

void write_image(const std::filesystem::path& path, const RgbImage& image, ImageFormat format, float exposure) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
    throw std::runtime_error(fmt::format("{}: image of {}x{} holds {} pixels", path.string(), image.width, image.height,
                                         image.pixels.size()));
  // Staged: a unique temporary beside the target, fsync'd and renamed only once complete.
  write_file_atomically(path, [&](const std::filesystem::path& tmp) {
    switch (format) {
    case ImageFormat::pfm: write_pfm(tmp, path, image); break;
    case ImageFormat::png: write_png(tmp, path, image, exposure); break;
    case ImageFormat::exr: write_exr(tmp, path, image); break;
    }
  });
}

RgbImage read_pfm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  std::string magic;
  long long w = 0, h = 0;
  double scale = 0.0;
  if (!(in >> magic >> w >> h >> scale) || magic != "PF")
    throw std::runtime_error(fmt::format("{}: not an RGB PFM header", path.string()));
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536)
    throw std::runtime_error(fmt::format("{}: PFM size {}x{} out of range", path.string(), w, h));
  if (scale >= 0.0) throw std::runtime_error(fmt::format("{}: big-endian PFM is not supported", path.string()));
  in.get(); // the single whitespace after the scale
  RgbImage image;
  image.width = static_cast<int>(w);
  image.height = static_cast<int>(h);
  image.pixels.resize(static_cast<std::size_t>(w * h));
  for (int y = image.height - 1; y >= 0; --y)
    for (int x = 0; x < image.width; ++x)
      if (!in.read(reinterpret_cast<char*>(&image.at(x, y)), sizeof(glm::vec3)))
        throw std::runtime_error(fmt::format("{}: truncated at row {}", path.string(), image.height - 1 - y));
  return image;
}

} // namespace slf::cook
