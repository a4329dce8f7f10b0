// SPDX-License-Identifier: Apache-2.0
// NumPy .npy reader and writer for HRDF arrays (npy_io.h).
//
// based on: the NPY format specification, numpy/lib/format.py (NEP 1): magic "\x93NUMPY",
// a version byte pair, a little-endian header length (uint16 in 1.0, uint32 in 2.0 and 3.0),
// then an ASCII (3.0: UTF-8) Python dict literal with 'descr', 'fortran_order' and 'shape',
// padded with spaces and a final '\n' so that the data starts 64-byte aligned.
//
// The file is untrusted: the header is parsed by a small strict parser (no general Python
// literal evaluation), every size is checked against the file's real size before anything is
// allocated or read, and the values are read in bounded chunks.
#include "slf/cook/eval/npy_io.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <glm/vec3.hpp>

#include "slf/math/ycbcr.h"

#include "slf/cook/write/staged_file.h"

namespace slf::cook {
namespace {

constexpr std::array<char, 6> kMagic{'\x93', 'N', 'U', 'M', 'P', 'Y'};
// Real headers are ~120 bytes; numpy itself refuses headers over 10000 bytes by default.
constexpr std::uint64_t kMaxHeaderBytes = 64 * 1024;
// At most 2^31 values (8 GiB as float32 in memory): far beyond any SLF this tool handles, and
// small enough that a hostile shape cannot ask for an absurd allocation.
constexpr std::uint64_t kMaxValues = std::uint64_t{1} << 31;
// Values are read and converted this many at a time.
constexpr std::size_t kChunkValues = std::size_t{1} << 16;

[[noreturn]] void fail(const std::filesystem::path& path, std::string_view what) {
  throw std::runtime_error(fmt::format("{}: {}", path.string(), what));
}

std::uint32_t read_le(const unsigned char* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// ---- the header dict -----------------------------------------------------------------------

struct NpyHeader {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::uint64_t> shape;
};

// A strict reader of the dict numpy writes: {'descr': '<f4', 'fortran_order': False,
// 'shape': (n, m1, m2), } in any key order, with optional whitespace and trailing commas.
// Throws std::runtime_error with a message (without the path) on anything else.
class HeaderParser {
public:
  explicit HeaderParser(std::string_view text) : s_(text) {}

  NpyHeader parse() {
    NpyHeader h;
    bool have_descr = false, have_order = false, have_shape = false;
    expect('{');
    while (true) {
      skip_ws();
      if (peek() == '}') break;
      const std::string key = parse_string();
      skip_ws();
      expect(':');
      skip_ws();
      if (key == "descr") {
        if (have_descr) error("duplicate key 'descr'");
        h.descr = parse_string();
        have_descr = true;
      } else if (key == "fortran_order") {
        if (have_order) error("duplicate key 'fortran_order'");
        h.fortran_order = parse_bool();
        have_order = true;
      } else if (key == "shape") {
        if (have_shape) error("duplicate key 'shape'");
        h.shape = parse_shape();
        have_shape = true;
      } else {
        error(fmt::format("unexpected key '{}'", key));
      }
      skip_ws();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() != '}') error("expected ',' or '}'");
    }
    ++pos_; // '}'
    skip_ws();
    if (pos_ != s_.size()) error("unexpected text after the dict");
    if (!have_descr) error("missing key 'descr'");
    if (!have_order) error("missing key 'fortran_order'");
    if (!have_shape) error("missing key 'shape'");
    return h;
  }

private:
  [[noreturn]] void error(std::string_view what) const {
    throw std::runtime_error(fmt::format("bad header at byte {}: {}", pos_, what));
  }
  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  void skip_ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
      ++pos_;
  }
  void expect(char c) {
    skip_ws();
    if (peek() != c) error(fmt::format("expected '{}'", c));
    ++pos_;
  }
  // A quoted string without escapes (numpy's keys and dtype strings never have any).
  std::string parse_string() {
    const char q = peek();
    if (q != '\'' && q != '"') error("expected a quoted string");
    const std::size_t start = ++pos_;
    while (pos_ < s_.size() && s_[pos_] != q) {
      if (s_[pos_] == '\\') error("escapes in strings are not supported");
      ++pos_;
    }
    if (pos_ >= s_.size()) error("unterminated string");
    return std::string(s_.substr(start, pos_++ - start));
  }
  bool parse_bool() {
    if (s_.substr(pos_, 4) == "True") {
      pos_ += 4;
      return true;
    }
    if (s_.substr(pos_, 5) == "False") {
      pos_ += 5;
      return false;
    }
    error("expected True or False");
  }
  std::uint64_t parse_uint() {
    if (!(peek() >= '0' && peek() <= '9')) error("expected a non-negative integer");
    std::uint64_t v = 0;
    while (peek() >= '0' && peek() <= '9') {
      const auto digit = static_cast<std::uint64_t>(peek() - '0');
      if (v > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) error("integer too large");
      v = v * 10 + digit;
      ++pos_;
    }
    return v;
  }
  // A tuple of integers: (), (a,), (a, b), (a, b,) ...
  std::vector<std::uint64_t> parse_shape() {
    std::vector<std::uint64_t> dims;
    if (peek() != '(') error("expected a tuple for 'shape'");
    ++pos_;
    while (true) {
      skip_ws();
      if (peek() == ')') break;
      if (dims.size() >= 32) error("too many dimensions");
      dims.push_back(parse_uint());
      skip_ws();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() != ')') error("expected ',' or ')' in 'shape'");
    }
    ++pos_; // ')'
    return dims;
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

// ---- reading --------------------------------------------------------------------------------

enum class Dtype { f4, f8 };

Dtype parse_dtype(const std::filesystem::path& path, const std::string& descr) {
  if (descr == "<f4") return Dtype::f4;
  if (descr == "<f8") return Dtype::f8;
  if (descr == ">f4" || descr == ">f8")
    fail(path, fmt::format("dtype '{}' is big-endian; only little-endian '<f4' and '<f8' are supported", descr));
  fail(path, fmt::format("unsupported dtype '{}'; expected '<f4' (float32) or '<f8' (float64)", descr));
}

struct Layout {
  std::size_t n = 0;
  int m1 = 0;
  int m2 = 0;
  int channels = 1; // 1 (Y) or 3 (RGB)
  std::uint64_t values = 0;
};

std::string shape_string(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

Layout parse_layout(const std::filesystem::path& path, const std::vector<std::uint64_t>& shape) {
  if (shape.size() != 3 && shape.size() != 4)
    fail(path, fmt::format("shape {} has rank {}; expected (n, m1, m2) or (n, m1, m2, 3)", shape_string(shape),
                           shape.size()));
  if (shape.size() == 4 && shape[3] != 3)
    fail(path, fmt::format("shape {}: the last axis must be 3 (RGB)", shape_string(shape)));
  for (std::size_t i = 0; i < 3; ++i)
    if (shape[i] == 0) fail(path, fmt::format("shape {} is empty", shape_string(shape)));
  // Multiply with a cap instead of overflowing: each factor is checked before it is used.
  std::uint64_t values = 1;
  for (const std::uint64_t d : shape) {
    if (d > kMaxValues || values > kMaxValues / d)
      fail(path, fmt::format("shape {} holds more than {} values", shape_string(shape), kMaxValues));
    values *= d;
  }
  constexpr auto kMaxDim = static_cast<std::uint64_t>(std::numeric_limits<int>::max());
  if (shape[1] > kMaxDim || shape[2] > kMaxDim) fail(path, fmt::format("shape {}: m1 or m2 too large", shape_string(shape)));
  Layout l;
  l.n = static_cast<std::size_t>(shape[0]);
  l.m1 = static_cast<int>(shape[1]);
  l.m2 = static_cast<int>(shape[2]);
  l.channels = shape.size() == 4 ? 3 : 1;
  l.values = values;
  return l;
}

// Reads `count` little-endian values of `dtype` into `out` as double.
void read_values(std::ifstream& in, Dtype dtype, std::size_t count, std::vector<unsigned char>& bytes,
                 std::vector<double>& out) {
  const std::size_t item = dtype == Dtype::f4 ? 4 : 8;
  bytes.resize(count * item);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* p = bytes.data() + i * item;
    if (dtype == Dtype::f4) {
      out[i] = static_cast<double>(std::bit_cast<float>(read_le(p, 4)));
    } else {
      const std::uint64_t lo = read_le(p, 4), hi = read_le(p + 4, 4);
      out[i] = std::bit_cast<double>(lo | (hi << 32));
    }
  }
}

} // namespace

NpyHrdfs read_npy_hrdfs(const std::filesystem::path& path, float peak) {
  if (!(peak > 0.0f) || !std::isfinite(peak)) fail(path, fmt::format("peak {} must be positive and finite", peak));
  std::error_code ec;
  const std::uint64_t file_size = std::filesystem::file_size(path, ec);
  if (ec) fail(path, fmt::format("cannot read: {}", ec.message()));
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, fmt::format("cannot open: {}", std::strerror(errno)));

  // Preamble: magic, version, header length.
  std::array<unsigned char, 12> pre{};
  if (file_size < 10) fail(path, fmt::format("{} bytes is too short for a .npy file", file_size));
  in.read(reinterpret_cast<char*>(pre.data()), 8);
  if (!in || std::memcmp(pre.data(), kMagic.data(), kMagic.size()) != 0) fail(path, "not a .npy file (bad magic)");
  const int major = pre[6], minor = pre[7];
  if (!((major == 1 || major == 2 || major == 3) && minor == 0))
    fail(path, fmt::format("unsupported .npy version {}.{}; expected 1.0, 2.0 or 3.0", major, minor));
  const int len_bytes = major == 1 ? 2 : 4;
  const std::uint64_t preamble = 8 + static_cast<std::uint64_t>(len_bytes);
  if (file_size < preamble) fail(path, "truncated header");
  in.read(reinterpret_cast<char*>(pre.data() + 8), len_bytes);
  if (!in) fail(path, "truncated header");
  const std::uint64_t header_len = read_le(pre.data() + 8, len_bytes);
  if (header_len > kMaxHeaderBytes) fail(path, fmt::format("header of {} bytes is implausibly large", header_len));
  if (header_len > file_size - preamble)
    fail(path, fmt::format("truncated header: {} bytes declared, {} in the file", header_len, file_size - preamble));
  std::string text(static_cast<std::size_t>(header_len), '\0');
  in.read(text.data(), static_cast<std::streamsize>(header_len));
  if (!in) fail(path, "truncated header");

  NpyHeader header;
  try {
    header = HeaderParser(text).parse();
  } catch (const std::runtime_error& e) {
    fail(path, e.what());
  }
  const Dtype dtype = parse_dtype(path, header.descr);
  if (header.fortran_order) fail(path, "fortran_order is True; only C-order arrays are supported");
  const Layout layout = parse_layout(path, header.shape);

  // Sizes against the real file before any allocation of the data's size.
  const std::uint64_t item = dtype == Dtype::f4 ? 4 : 8;
  const std::uint64_t data_bytes = layout.values * item; // <= 2^34: no overflow
  const std::uint64_t available = file_size - preamble - header_len;
  if (available < data_bytes)
    fail(path, fmt::format("truncated data: shape {} needs {} bytes, the file has {}", shape_string(header.shape),
                           data_bytes, available));
  if (available > data_bytes)
    fail(path, fmt::format("{} unexpected bytes after the data of shape {}", available - data_bytes,
                           shape_string(header.shape)));

  NpyHrdfs result;
  result.planes = layout.channels;
  result.slf = make_raw_slf(layout.n, layout.m1, layout.m2);
  result.slf.name = path.stem().string();
  result.slf.peak = peak;
  const std::uint64_t per_hrdf = static_cast<std::uint64_t>(layout.m1) * static_cast<std::uint64_t>(layout.m2) *
                                 static_cast<std::uint64_t>(layout.channels);
  std::vector<unsigned char> bytes;
  std::vector<double> chunk;
  // Chunks hold whole pixels (a multiple of 3 values) so RGB triples never straddle them.
  const std::size_t chunk_values = kChunkValues - kChunkValues % 3;
  std::uint64_t done = 0;
  while (done < layout.values) {
    const auto count = static_cast<std::size_t>(std::min<std::uint64_t>(chunk_values, layout.values - done));
    read_values(in, dtype, count, bytes, chunk);
    if (!in) fail(path, fmt::format("read failed at value {}", done));
    for (std::size_t k = 0; k < count; ++k) {
      if (!std::isfinite(chunk[k]))
        fail(path, fmt::format("non-finite value {} at flat index {} (HRDF {})", chunk[k], done + k,
                               (done + k) / per_hrdf));
      if (std::abs(chunk[k]) > static_cast<double>(std::numeric_limits<float>::max()))
        fail(path, fmt::format("value {} at flat index {} (HRDF {}) is out of float range", chunk[k], done + k,
                               (done + k) / per_hrdf));
    }
    if (layout.channels == 1) {
      float* y = result.slf.plane(PlaneId::y).values.data() + done;
      for (std::size_t k = 0; k < count; ++k) y[k] = static_cast<float>(chunk[k]);
    } else {
      const std::size_t first = static_cast<std::size_t>(done / 3);
      for (std::size_t k = 0; k < count / 3; ++k) {
        const glm::vec3 ycc = rgb_to_ycbcr(glm::vec3(static_cast<float>(chunk[3 * k]), static_cast<float>(chunk[3 * k + 1]),
                                                     static_cast<float>(chunk[3 * k + 2])));
        result.slf.plane(PlaneId::y).values[first + k] = ycc.x;
        result.slf.plane(PlaneId::cb).values[first + k] = ycc.y;
        result.slf.plane(PlaneId::cr).values[first + k] = ycc.z;
      }
    }
    done += count;
  }
  return result;
}

// ---- writing --------------------------------------------------------------------------------

namespace {

// The version 1.0 preamble and header for a float32 C-order array, padded with spaces and a
// '\n' to a multiple of 64 bytes, as numpy writes it.
std::string npy_header_f4(const HrdfPlane& plane) {
  std::string dict = fmt::format("{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}, {}), }}", plane.n,
                                 plane.m1, plane.m2);
  const std::size_t unpadded = kMagic.size() + 2 + 2 + dict.size() + 1; // + '\n'
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');
  const auto len = static_cast<std::uint16_t>(dict.size());
  std::string out(kMagic.data(), kMagic.size());
  out.push_back('\x01');
  out.push_back('\x00');
  out.push_back(static_cast<char>(len & 0xFF));
  out.push_back(static_cast<char>(len >> 8));
  return out + dict;
}

} // namespace

void write_npy_plane(const std::filesystem::path& path, const HrdfPlane& plane) {
  if (plane.values.size() != plane.n * plane.hrdf_size())
    fail(path, fmt::format("plane holds {} values, expected {} x {} x {}", plane.values.size(), plane.n, plane.m1,
                           plane.m2));
  // Staged (write/staged_file.h): a failed write never leaves a half file behind.
  write_file_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(path, fmt::format("cannot open the temporary {}: {}", tmp.string(), std::strerror(errno)));
    const std::string header = npy_header_f4(plane);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    std::vector<unsigned char> bytes;
    for (std::size_t done = 0; done < plane.values.size(); done += kChunkValues) {
      const std::size_t count = std::min(kChunkValues, plane.values.size() - done);
      bytes.resize(count * 4);
      for (std::size_t k = 0; k < count; ++k) {
        const auto bits = std::bit_cast<std::uint32_t>(plane.values[done + k]);
        for (int b = 0; b < 4; ++b) bytes[4 * k + static_cast<std::size_t>(b)] = static_cast<unsigned char>(bits >> (8 * b));
      }
      out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    }
    out.close();
    if (!out) fail(path, "write failed");
  });
}

} // namespace slf::cook
