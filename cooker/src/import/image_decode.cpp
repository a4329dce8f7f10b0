// SPDX-License-Identifier: Apache-2.0
// Image decoding with format and size checks (image_decode.h).
//
// based on: the PNG signature (ISO/IEC 15948, 5.2: 89 50 4E 47 0D 0A 1A 0A), the JPEG SOI
// marker (ITU T.81: FF D8 FF), the Radiance RGBE header ("#?RADIANCE" / "#?RGBE");
// stb_image's stbi_info_from_memory reads only the header, so the limits are checked before
// stbi_load_from_memory allocates.
#include "image_decode.h"

#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <stb_image.h>

namespace slf::cook::import {
namespace {

bool starts_with(std::span<const unsigned char> b, const char* magic, std::size_t n) {
  return b.size() >= n && std::memcmp(b.data(), magic, n) == 0;
}

std::string looks_like(std::span<const unsigned char> b) {
  if (starts_with(b, "GIF8", 4)) return "GIF";
  if (starts_with(b, "BM", 2)) return "BMP";
  if (starts_with(b, "#?", 2)) return "Radiance HDR";
  if (starts_with(b, "RIFF", 4)) return "RIFF/WebP";
  if (starts_with(b, "\xABKTX", 4)) return "KTX";
  if (starts_with(b, "8BPS", 4)) return "PSD";
  return "unknown";
}

void check_size(std::uint64_t w, std::uint64_t h, const ImageLimits& limits) {
  if (w == 0 || h == 0) throw std::runtime_error(fmt::format("invalid dimensions {}x{}", w, h));
  if (w > static_cast<std::uint64_t>(limits.max_width) || h > static_cast<std::uint64_t>(limits.max_height) ||
      w * h > limits.max_pixels)
    throw std::runtime_error(fmt::format("dimensions {}x{} exceed the limits {}x{} and {} pixels", w, h, limits.max_width,
                                         limits.max_height, limits.max_pixels));
}

std::uint32_t be(std::span<const unsigned char> b, std::size_t at, int bytes) {
  std::uint32_t v = 0;
  for (int k = 0; k < bytes; ++k) v = v << 8 | b[at + static_cast<std::size_t>(k)];
  return v;
}

// Width and height from the PNG IHDR chunk or the JPEG start-of-frame segment, read directly:
// stb_image's own info call refuses some sizes with a generic "unknown image type", and the
// limit must be reported as such. Returns false when the header is not found.
bool header_size(std::span<const unsigned char> b, bool png, std::uint64_t& w, std::uint64_t& h) {
  if (png) {
    if (b.size() < 24 || std::memcmp(b.data() + 12, "IHDR", 4) != 0) return false;
    w = be(b, 16, 4);
    h = be(b, 20, 4);
    return true;
  }
  std::size_t at = 2; // after SOI
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) return false;
    const unsigned char marker = b[at + 1];
    if (marker == 0xFF) { // fill byte
      ++at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) { // no length field
      at += 2;
      continue;
    }
    const std::size_t length = be(b, at + 2, 2);
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (at + 9 > b.size()) return false;
      h = be(b, at + 5, 2);
      w = be(b, at + 7, 2);
      return true;
    }
    if (length < 2) return false;
    at += 2 + length;
  }
  return false;
}

int as_int_size(std::span<const unsigned char> bytes) {
  if (bytes.size() > 0x7FFFFFFF) throw std::runtime_error("image data over 2 GiB");
  return static_cast<int>(bytes.size());
}

// Every PNG chunk inside the file, and the image data inflating to no more than the image its
// IHDR declares. stb_image trusts both: it grows its IDAT buffer to a chunk's declared length
// before reading it (a 300-byte file declaring a 1.2 GB chunk allocates 1.2 GB; found by
// fuzz.image_decode_fuzz), and it inflates the image data into a buffer that grows without
// bound (a deflate bomb expands 1032:1). Here the data is inflated once into a buffer of the
// declared size, with stb_image's own inflater, which fails when the output does not fit.
void check_png_structure(std::span<const unsigned char> b, std::uint64_t w, std::uint64_t h) {
  std::size_t at = 8;
  std::vector<unsigned char> idat;
  int bit_depth = 0, color_type = -1, interlace = 0;
  bool ended = false;
  while (!ended) {
    if (at + 12 > b.size()) throw std::runtime_error(fmt::format("PNG: truncated at byte {} (no IEND chunk)", at));
    const std::uint64_t length = be(b, at, 4);
    const std::string type(reinterpret_cast<const char*>(b.data() + at + 4), 4);
    if (length > b.size() - at - 12)
      throw std::runtime_error(
          fmt::format("PNG: chunk '{}' at byte {} declares {} bytes but the file has {} left", type, at, length, b.size() - at - 12));
    const unsigned char* data = b.data() + at + 8;
    if (type == "IHDR" && length >= 13) {
      bit_depth = data[8];
      color_type = data[9];
      interlace = data[12];
    } else if (type == "IDAT") {
      idat.insert(idat.end(), data, data + length);
    } else if (type == "IEND") {
      ended = true;
    }
    at += 12 + static_cast<std::size_t>(length);
  }
  int channels = 0;
  switch (color_type) {
  case 0: case 3: channels = 1; break;
  case 2: channels = 3; break;
  case 4: channels = 2; break;
  case 6: channels = 4; break;
  default: throw std::runtime_error(fmt::format("PNG: colour type {} is not one of 0, 2, 3, 4, 6", color_type));
  }
  if (bit_depth != 1 && bit_depth != 2 && bit_depth != 4 && bit_depth != 8 && bit_depth != 16)
    throw std::runtime_error(fmt::format("PNG: bit depth {} is not 1, 2, 4, 8 or 16", bit_depth));
  // Filtered scanlines: one filter byte per row; Adam7 stores seven reduced images.
  const std::uint64_t bits = static_cast<std::uint64_t>(channels) * static_cast<std::uint64_t>(bit_depth);
  const auto scanlines = [&](std::uint64_t pw, std::uint64_t ph) { return pw == 0 || ph == 0 ? 0 : ph * (1 + (pw * bits + 7) / 8); };
  std::uint64_t raw = 0;
  if (interlace == 0) {
    raw = scanlines(w, h);
  } else {
    static constexpr int x0[7] = {0, 4, 0, 2, 0, 1, 0}, y0[7] = {0, 0, 4, 0, 2, 0, 1};
    static constexpr int dx[7] = {8, 8, 4, 4, 2, 2, 1}, dy[7] = {8, 8, 8, 4, 4, 2, 2};
    for (int p = 0; p < 7; ++p)
      raw += scanlines((w + static_cast<std::uint64_t>(dx[p] - x0[p] - 1)) / static_cast<std::uint64_t>(dx[p]),
                       (h + static_cast<std::uint64_t>(dy[p] - y0[p] - 1)) / static_cast<std::uint64_t>(dy[p]));
  }
  if (idat.empty()) throw std::runtime_error("PNG: no IDAT chunk");
  if (raw > 0x7FFFFFFF || idat.size() > 0x7FFFFFFF) throw std::runtime_error("PNG: image data over 2 GiB");
  std::vector<char> inflated(static_cast<std::size_t>(raw));
  const int n = stbi_zlib_decode_buffer(inflated.data(), static_cast<int>(raw), reinterpret_cast<const char*>(idat.data()),
                                        static_cast<int>(idat.size()));
  if (n < 0)
    throw std::runtime_error(fmt::format("PNG: the image data does not inflate to the {}x{} image the header declares "
                                         "({} bytes of scanlines): corrupt, or larger than declared",
                                         w, h, raw));
}

} // namespace

void decode_texture(std::span<const unsigned char> bytes, const ImageLimits& limits, Image& out) {
  const bool png = starts_with(bytes, "\x89PNG\r\n\x1a\n", 8);
  const bool jpeg = starts_with(bytes, "\xFF\xD8\xFF", 3);
  if (!png && !jpeg)
    throw std::runtime_error(fmt::format("not a PNG or JPEG image (looks like: {}); only PNG and JPEG are supported", looks_like(bytes)));
  const int size = as_int_size(bytes);
  std::uint64_t hw = 0, hh = 0;
  if (!header_size(bytes, png, hw, hh))
    throw std::runtime_error(fmt::format("no {} found", png ? "PNG IHDR chunk" : "JPEG start-of-frame segment"));
  check_size(hw, hh, limits);
  if (png) check_png_structure(bytes, hw, hh);
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes.data(), size, &w, &h, &channels))
    throw std::runtime_error(fmt::format("unreadable {} header: {}", png ? "PNG" : "JPEG", stbi_failure_reason()));
  check_size(static_cast<std::uint64_t>(w), static_cast<std::uint64_t>(h), limits);
  std::unique_ptr<unsigned char, void (*)(void*)> pixels(stbi_load_from_memory(bytes.data(), size, &w, &h, &channels, 4),
                                                          &stbi_image_free);
  if (!pixels) throw std::runtime_error(fmt::format("{} decode failed: {}", png ? "PNG" : "JPEG", stbi_failure_reason()));
  if (static_cast<std::uint64_t>(w) != hw || static_cast<std::uint64_t>(h) != hh)
    throw std::runtime_error(fmt::format("the decoder sees {}x{} but the header says {}x{}", w, h, hw, hh));
  out.width = w;
  out.height = h;
  out.rgba.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
}

void decode_hdr(std::span<const unsigned char> bytes, const ImageLimits& limits, int& width, int& height,
                std::vector<float>& rgb) {
  if (!starts_with(bytes, "#?RADIANCE", 10) && !starts_with(bytes, "#?RGBE", 6))
    throw std::runtime_error(fmt::format("not a Radiance .hdr image (looks like: {})", looks_like(bytes)));
  const int size = as_int_size(bytes);
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes.data(), size, &w, &h, &channels))
    throw std::runtime_error(fmt::format("unreadable .hdr header: {}", stbi_failure_reason()));
  check_size(static_cast<std::uint64_t>(w), static_cast<std::uint64_t>(h), limits);
  std::unique_ptr<float, void (*)(void*)> pixels(stbi_loadf_from_memory(bytes.data(), size, &w, &h, &channels, 3),
                                                  &stbi_image_free);
  if (!pixels) throw std::runtime_error(fmt::format(".hdr decode failed: {}", stbi_failure_reason()));
  check_size(static_cast<std::uint64_t>(w), static_cast<std::uint64_t>(h), limits);
  width = w;
  height = h;
  rgb.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
}

} // namespace slf::cook::import
