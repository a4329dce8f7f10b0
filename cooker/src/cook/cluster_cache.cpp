// SPDX-License-Identifier: Apache-2.0
#include "cluster_cache.h"

#include <cstring>
#include <fstream>
#include <iterator>
#include <span>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <xxhash.h>

#include "slf/cook/common/cache_folder.h"
#include "slf/cook/write/staged_file.h"

namespace slf::cook::detail {
namespace {

constexpr char kMagic[8] = {'S', 'L', 'F', 'C', 'L', 'U', 'S', '1'};

void put_u64(std::string& out, std::uint64_t v) {
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xFFu));
}

std::uint64_t get_u64(const std::string& in, std::size_t at) {
  std::uint64_t v = 0;
  for (int b = 0; b < 8; ++b) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + static_cast<std::size_t>(b)])) << (8 * b);
  return v;
}

std::filesystem::path cluster_cache_path(const std::filesystem::path& dir, const RawSlfCacheKey& key) {
  return dir / (key.hex() + ".clusters");
}

} // namespace

RawSlfCacheKey cluster_cache_key(const RawSlfCacheKey& raw, const ObjectEncodeParams& params) {
  std::string k;
  put_u64(k, kClusterCacheVersion);
  put_u64(k, raw.high);
  put_u64(k, raw.low);
  put_u64(k, params.clusters);
  for (const PlaneParams& p : params.planes) put_u64(k, p.subsample_2x ? 1 : 0);
  put_u64(k, params.options.seed);
  const XXH128_hash_t h = XXH3_128bits(k.data(), k.size());
  return {h.high64, h.low64};
}

std::optional<ObjectClusters> load_clusters(const std::filesystem::path& dir, const RawSlfCacheKey& key,
                                            const std::array<std::size_t, 3>& sizes, std::size_t clusters) {
  const std::filesystem::path path = cluster_cache_path(dir, key);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  std::size_t expected = sizeof kMagic + 8;
  for (std::size_t n : sizes) expected += 8 + 4 * n;
  if (ec || size != expected) return std::nullopt; // checked before reading: never a huge allocation
  std::ifstream in(path, std::ios::binary);
  std::string bytes(expected, '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(expected))) return std::nullopt;
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return std::nullopt;
  if (XXH3_64bits(bytes.data(), expected - 8) != get_u64(bytes, expected - 8)) return std::nullopt;
  ObjectClusters out;
  std::size_t at = sizeof kMagic;
  for (int p = 0; p < 3; ++p) {
    if (get_u64(bytes, at) != sizes[p]) return std::nullopt;
    at += 8;
    out[p].resize(sizes[p]);
    std::memcpy(out[p].data(), bytes.data() + at, 4 * sizes[p]); // little-endian, as written
    at += 4 * sizes[p];
    for (std::uint32_t id : out[p])
      if (id >= clusters) return std::nullopt;
  }
  mark_cache_entry_used(path);
  return out;
}

void store_clusters(const std::filesystem::path& dir, const RawSlfCacheKey& key, const ObjectClusters& clusters) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the cache folder: {}", dir.string(), ec.message()));
  std::string bytes(kMagic, sizeof kMagic);
  for (const auto& plane : clusters) {
    put_u64(bytes, plane.size());
    bytes.append(reinterpret_cast<const char*>(plane.data()), 4 * plane.size());
  }
  put_u64(bytes, XXH3_64bits(bytes.data(), bytes.size()));
  write_file_atomically(cluster_cache_path(dir, key), std::as_bytes(std::span(bytes.data(), bytes.size())));
}

} // namespace slf::cook::detail
