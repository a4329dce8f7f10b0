// SPDX-License-Identifier: Apache-2.0
// Safe file access for the importer (safe_files.h).
//
// based on: RFC 3986 sections 2.1 (percent-encoding) and 4.2 (relative references); the
// glTF 2.0 specification, section 4.4 (binary glTF layout: 12-byte header, chunks of
// length + type + data, JSON chunk first, BIN chunk second and optional, 4-byte alignment).
#include "safe_files.h"

#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace slf::cook::import {
namespace fs = std::filesystem;
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::uint32_t read_u32(std::span<const unsigned char> b, std::size_t at) {
  return std::uint32_t{b[at]} | std::uint32_t{b[at + 1]} << 8 | std::uint32_t{b[at + 2]} << 16 |
         std::uint32_t{b[at + 3]} << 24;
}

// True when `p` is `folder` or lies below it, compared component by component (so that
// "/scenes/a" does not count as inside "/scenes/ab").
bool is_within(const fs::path& folder, const fs::path& p) {
  auto f = folder.begin();
  auto q = p.begin();
  for (; f != folder.end(); ++f, ++q) {
    if (f->empty()) continue; // a trailing separator gives an empty last component
    if (q == p.end() || *f != *q) return false;
  }
  return true;
}

} // namespace

std::string percent_decode(std::string_view uri) {
  std::string out;
  out.reserve(uri.size());
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      out += uri[i];
      continue;
    }
    const int hi = i + 1 < uri.size() ? hex_value(uri[i + 1]) : -1;
    const int lo = i + 2 < uri.size() ? hex_value(uri[i + 2]) : -1;
    if (hi < 0 || lo < 0)
      throw std::runtime_error(fmt::format("malformed percent-escape at character {}", i));
    const char c = static_cast<char>(hi * 16 + lo);
    if (c == '\0') throw std::runtime_error("percent-escape decodes to a NUL byte");
    out += c;
    i += 2;
  }
  return out;
}

std::string tinygltf_urldecode(std::string_view str) {
  // Mirrors dlib::urldecode in tiny_gltf.h 2.7.0 byte for byte (including its handling of
  // '+' and of invalid hex digits, which decode as 0).
  const auto from_hex = [](unsigned char ch) -> unsigned char {
    if (ch <= '9' && ch >= '0') return static_cast<unsigned char>(ch - '0');
    if (ch <= 'f' && ch >= 'a') return static_cast<unsigned char>(ch - 'a' + 10);
    if (ch <= 'F' && ch >= 'A') return static_cast<unsigned char>(ch - 'A' + 10);
    return 0;
  };
  std::string result;
  for (std::size_t i = 0; i < str.size(); ++i) {
    if (str[i] == '+') {
      result += ' ';
    } else if (str[i] == '%' && str.size() > i + 2) {
      const unsigned char ch1 = from_hex(static_cast<unsigned char>(str[i + 1]));
      const unsigned char ch2 = from_hex(static_cast<unsigned char>(str[i + 2]));
      result += static_cast<char>(static_cast<unsigned char>((ch1 << 4) | ch2));
      i += 2;
    } else {
      result += str[i];
    }
  }
  return result;
}

fs::path resolve_in_folder(const fs::path& folder, std::string_view uri) {
  if (uri.empty()) throw std::runtime_error("empty URI");
  const std::string decoded = percent_decode(uri);
  // A scheme ("file:", "http:") or a drive letter: RFC 3986 forbids ':' in the first segment
  // of a relative reference, so any ':' before the first '/' means "not relative".
  const std::size_t colon = decoded.find(':');
  if (colon != std::string::npos && colon < decoded.find('/'))
    throw std::runtime_error(fmt::format("URI '{}' has a scheme; only relative paths are allowed", uri));
  if (decoded.front() == '/')
    throw std::runtime_error(fmt::format("URI '{}' is an absolute path; only paths inside the scene folder are allowed", uri));
  if (decoded.find('\\') != std::string::npos)
    throw std::runtime_error(fmt::format("URI '{}' contains a backslash; URIs separate folders with '/'", uri));

  const fs::path lexical = (folder / fs::path(decoded)).lexically_normal();
  if (!is_within(folder, lexical))
    throw std::runtime_error(fmt::format("URI '{}' (decoded '{}') leaves the scene folder", uri, decoded));

  std::error_code ec;
  const fs::file_status st = fs::status(lexical, ec);
  if (ec || !fs::exists(st))
    throw std::runtime_error(fmt::format("URI '{}': file '{}' not found", uri, lexical.string()));
  const fs::path real = fs::weakly_canonical(lexical, ec);
  if (ec) throw std::runtime_error(fmt::format("URI '{}': cannot resolve '{}': {}", uri, lexical.string(), ec.message()));
  if (!is_within(folder, real))
    throw std::runtime_error(fmt::format("URI '{}': a symlink leads outside the scene folder (to '{}')", uri, real.string()));
  if (!fs::is_regular_file(st))
    throw std::runtime_error(fmt::format("URI '{}': '{}' is not a regular file", uri, lexical.string()));
  return real;
}

std::vector<unsigned char> FileBudget::read(const fs::path& path) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot read '{}': {}", path.string(), ec.message()));
  if (size > max_file_)
    throw std::runtime_error(fmt::format("'{}' has {} bytes, over the cap max_file_bytes = {}", path.string(), size, max_file_));
  if (total_ + size > max_total_)
    throw std::runtime_error(fmt::format("reading '{}' ({} bytes) takes the files read to {} bytes, over the cap max_total_bytes = {}",
                                         path.string(), size, total_ + size, max_total_));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot open '{}'", path.string()));
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw std::runtime_error(fmt::format("'{}' shrank while being read ({} of {} bytes)", path.string(), in.gcount(), size));
  total_ += size;
  files_.push_back(path);
  return bytes;
}

namespace {
void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<unsigned char>(v >> (8 * k)));
}

} // namespace

std::vector<unsigned char> make_glb(const std::string& text, std::span<const unsigned char> bin) {
  std::string json_chunk = text;
  while (json_chunk.size() % 4 != 0) json_chunk += ' ';
  const std::size_t total = 12 + 8 + json_chunk.size() + (bin.empty() ? 0 : 8 + bin.size());
  if (total > 0xFFFFFFFFu) throw std::runtime_error("GLB over 4 GiB");
  std::vector<unsigned char> out;
  out.reserve(total);
  out.insert(out.end(), {'g', 'l', 'T', 'F'});
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(total));
  put_u32(out, static_cast<std::uint32_t>(json_chunk.size()));
  put_u32(out, 0x4E4F534Au);
  out.insert(out.end(), json_chunk.begin(), json_chunk.end());
  if (!bin.empty()) {
    put_u32(out, static_cast<std::uint32_t>(bin.size()));
    put_u32(out, 0x004E4942u);
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

bool is_glb(std::span<const unsigned char> bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

GlbChunks parse_glb(std::span<const unsigned char> b) {
  if (b.size() < 12) throw std::runtime_error(fmt::format("GLB: truncated header ({} of 12 bytes)", b.size()));
  if (!is_glb(b)) {
    std::string magic;
    for (std::size_t i = 0; i < 4; ++i)
      magic += (b[i] >= 32 && b[i] < 127) ? static_cast<char>(b[i]) : '?';
    throw std::runtime_error(fmt::format("GLB: bad magic '{}' at byte 0 (expected 'glTF')", magic));
  }
  const std::uint32_t version = read_u32(b, 4);
  if (version != 2) throw std::runtime_error(fmt::format("GLB: version {} at byte 4 (only 2 is supported)", version));
  const std::uint32_t length = read_u32(b, 8);
  if (length != b.size())
    throw std::runtime_error(fmt::format("GLB: header length {} at byte 8 but the file has {} bytes{}", length, b.size(),
                                         length > b.size() ? " (truncated)" : ""));
  GlbChunks out;
  std::size_t at = 12;
  int index = 0;
  while (at < b.size()) {
    if (b.size() - at < 8)
      throw std::runtime_error(fmt::format("GLB: truncated chunk header at byte {}", at));
    const std::uint32_t chunk_length = read_u32(b, at);
    const std::uint32_t type = read_u32(b, at + 4);
    if (chunk_length > b.size() - at - 8)
      throw std::runtime_error(fmt::format("GLB: chunk {} at byte {} has length {}, past the end of the file ({} bytes)",
                                           index, at, chunk_length, b.size()));
    if (chunk_length % 4 != 0)
      throw std::runtime_error(fmt::format("GLB: chunk {} at byte {} has length {}, not a multiple of 4", index, at, chunk_length));
    const std::span<const unsigned char> data = b.subspan(at + 8, chunk_length);
    if (index == 0) {
      if (type != 0x4E4F534Au) throw std::runtime_error("GLB: the first chunk (byte 12) is not JSON");
      if (chunk_length == 0) throw std::runtime_error("GLB: empty JSON chunk at byte 12");
      out.json = data;
    } else if (index == 1 && type == 0x004E4942u) {
      out.bin = data;
    } else if (type == 0x4E4F534Au || type == 0x004E4942u) {
      throw std::runtime_error(fmt::format("GLB: chunk {} at byte {} repeats a JSON or BIN chunk", index, at));
    }
    at += 8 + std::size_t{chunk_length};
    ++index;
  }
  if (out.json.empty()) throw std::runtime_error("GLB: no JSON chunk");
  return out;
}

} // namespace slf::cook::import
