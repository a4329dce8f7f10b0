// SPDX-License-Identifier: Apache-2.0
#include "ceob_anneal_file.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "slf/cook/write/staged_file.h"

namespace slf::cook::detail {
namespace {

constexpr char kMagic[8] = {'S', 'L', 'F', 'A', 'N', 'N', 'L', '1'};
constexpr std::uint32_t kBlack = 1, kMeanKept = 2, kConverged = 4;
// Magic, flags, levels, sweeps, binariness, training size; then per dictionary its count; the checksum.
constexpr std::size_t kFixedBytes = 8 + 4 + 4 + 4 + 8 + 8 + 8 + 8 + 8;

template <class T>
void put(std::string& out, T v) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T)); // little-endian, as every target of the project
  out.append(raw, sizeof(T));
}

// Reads a T at `at` when it fits, advancing `at`.
template <class T>
bool get(const std::string& in, std::size_t& at, T& v) {
  if (in.size() - at < sizeof(T)) return false;
  std::memcpy(&v, in.data() + at, sizeof(T));
  at += sizeof(T);
  return true;
}

bool get_floats(const std::string& in, std::size_t& at, std::vector<float>& out, std::size_t floats) {
  std::uint64_t count = 0;
  if (!get(in, at, count) || (count != 0 && count != floats) || (in.size() - at) / sizeof(float) < count) return false;
  out.resize(static_cast<std::size_t>(count));
  if (count > 0) std::memcpy(out.data(), in.data() + at, out.size() * sizeof(float)); // an empty vector's data() may be null
  at += out.size() * sizeof(float);
  return true;
}

} // namespace

std::filesystem::path anneal_file_path(const std::filesystem::path& dir, XXH128_hash_t key) {
  return dir / (fmt::format("{:016x}{:016x}", key.high64, key.low64) + ".anneal");
}

std::optional<AnnealedPairs> load_annealed(const std::filesystem::path& dir, XXH128_hash_t key, std::size_t floats) {
  const std::filesystem::path path = anneal_file_path(dir, key);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  // Only the two sizes an entry of `floats` values can have (trained pairs or none) are read:
  // a damaged or foreign file costs no allocation.
  const std::uintmax_t one = kFixedBytes + floats * sizeof(float), two = one + floats * sizeof(float);
  if (ec || (size != one && size != two)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) return std::nullopt;
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return std::nullopt;
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + bytes.size() - 8, 8);
  if (XXH3_64bits(bytes.data(), bytes.size() - 8) != sum) return std::nullopt;
  bytes.resize(bytes.size() - 8);
  std::size_t at = sizeof kMagic;
  std::uint32_t flags = 0;
  std::int32_t levels = 0, sweeps = 0;
  double binariness = 0.0;
  std::uint64_t training = 0;
  AnnealedPairs out;
  if (!get(bytes, at, flags) || !get(bytes, at, levels) || !get(bytes, at, sweeps) || !get(bytes, at, binariness) ||
      !get(bytes, at, training) || !get_floats(bytes, at, out.start, floats) || !get_floats(bytes, at, out.trained, floats) ||
      at != bytes.size() || out.start.size() != floats)
    return std::nullopt;
  out.black = (flags & kBlack) != 0;
  out.mean_kept = (flags & kMeanKept) != 0;
  out.trace.mean_kept = out.mean_kept;
  out.trace.converged = (flags & kConverged) != 0;
  out.trace.levels = levels;
  out.trace.sweeps = sweeps;
  out.trace.binariness = binariness;
  out.trace.training_size = static_cast<std::size_t>(training);
  return out;
}

void store_annealed(const std::filesystem::path& dir, XXH128_hash_t key, const AnnealedPairs& pairs) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the cache folder: {}", dir.string(), ec.message()));
  std::string bytes(kMagic, sizeof kMagic);
  put(bytes, (pairs.black ? kBlack : 0u) | (pairs.mean_kept ? kMeanKept : 0u) | (pairs.trace.converged ? kConverged : 0u));
  put(bytes, std::int32_t{pairs.trace.levels});
  put(bytes, std::int32_t{pairs.trace.sweeps});
  put(bytes, pairs.trace.binariness);
  put(bytes, std::uint64_t{pairs.trace.training_size});
  for (const std::vector<float>* v : {&pairs.start, &pairs.trained}) {
    put(bytes, std::uint64_t{v->size()});
    bytes.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(float));
  }
  put(bytes, std::uint64_t{XXH3_64bits(bytes.data(), bytes.size())});
  write_file_atomically(anneal_file_path(dir, key), std::as_bytes(std::span(bytes.data(), bytes.size())));
}

} // namespace slf::cook::detail
