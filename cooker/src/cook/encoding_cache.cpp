// SPDX-License-Identifier: Apache-2.0
#include "encoding_cache.h"

#include <bit>
#include <cstring>

#include <fmt/format.h>
#include <xxhash.h>

#include "slf/cook/common/cache_folder.h"
#include "slf/cook/write/slf_writer.h"
#include "slf/format/slf_format.h"
#include "slf/format/slf_reader.h"

namespace slf::cook::detail {
namespace {

// Fixed-width little fields appended one by one: different parameters cannot collide.
struct KeyBytes {
  std::string bytes;
  void u64(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) bytes.push_back(static_cast<char>((v >> (8 * b)) & 0xFFu));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
};

} // namespace

RawSlfCacheKey encoding_cache_key(const RawSlfCacheKey& raw, const ObjectEncodeParams& params) {
  KeyBytes k;
  k.u64(kEncodingCacheVersion);
  k.u64(format::kMajorVersion);
  k.u64(format::kMinorVersion);
  k.u64(raw.high);
  k.u64(raw.low);
  k.u64(static_cast<std::uint64_t>(params.method));
  k.u64(params.clusters);
  for (const PlaneParams& p : params.planes) {
    const CodecParams& c = p.codec;
    k.u64(c.k), k.u64(c.t), k.f64(c.epsilon), k.f64(c.peak), k.f64(c.train_fraction), k.f64(c.membership_tolerance),
        k.u64(c.ksvd_iterations), k.u64(c.storage_fp16 ? 1 : 0), k.u64(p.subsample_2x ? 1 : 0), k.u64(c.anneal ? 1 : 0),
        k.u64(c.cluster_means ? 1 : 0);
  }
  k.u64(params.options.seed);
  k.u64(params.options.round_to_fp16 ? 1 : 0);
  const XXH128_hash_t h = XXH3_128bits(k.bytes.data(), k.bytes.size());
  return {h.high64, h.low64};
}

std::filesystem::path encoding_cache_path(const std::filesystem::path& dir, const RawSlfCacheKey& key) {
  return dir / (key.hex() + ".enc.slf");
}

std::optional<SlfObject> load_encoding(const std::filesystem::path& dir, const RawSlfCacheKey& key, const std::string& name) {
  const std::filesystem::path path = encoding_cache_path(dir, key);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  Result<SlfAsset> asset = load_asset(path);
  if (!asset || asset.value().objects.size() != 1 || asset.value().objects[0].name != name) return std::nullopt;
  mark_cache_entry_used(path);
  return std::move(asset.value().objects[0]);
}

void store_encoding(const std::filesystem::path& dir, const RawSlfCacheKey& key, const SlfObject& object) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the cache folder: {}", dir.string(), ec.message()));
  SlfAsset asset;
  asset.objects.push_back(object);
  // Uncompressed: the cache favours load speed, and nobody ships it.
  write_slf(encoding_cache_path(dir, key), asset, {.compression = SectionCompression::none});
}

} // namespace slf::cook::detail
