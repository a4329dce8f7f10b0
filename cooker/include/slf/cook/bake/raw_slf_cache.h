// SPDX-License-Identifier: Apache-2.0
// The RawSlf cache (DESIGN.md: the bake's output is cached on disk, keyed by a hash of
// everything it depends on, so that encoding never re-bakes).
//
// Key: XXH3-128 over an explicit, field-by-field serialisation (never raw struct bytes, which
// hold padding) of the whole Scene's geometry, materials, images, lights, area lights and
// environment (every object's light reaches every other), the ObjectSamples, every BakeParams
// field except `threads` (the output does not depend on it) and kRawSlfCacheVersion. Names of
// meshes and of the object are included (RawSlf::name comes from them); file paths, cameras,
// import warnings and statistics are not (the bake does not read them).
//
// File DIR/<32 hex digits of the key>.rawslf, little-endian:
//   offset 0   8 bytes  magic "SLFRAWC\0"
//          8   u32      kRawSlfCacheVersion
//         12   u32      m1
//         16   u32      m2
//         20   u32      name length L (<= 4096)
//         24   u64      n
//         32   f32      peak
//         36   u32      0 (reserved)
//         40   L bytes  name (UTF-8, no terminator)
//     40 + L   f32[3 n m1 m2]  the Y, Cb and Cr planes, each HrdfPlane::values in order
//    then      u64      XXH3-64 of every byte before it
// Stores write a temporary file in DIR and rename it into place, so a reader never sees a
// half-written entry.
//
// Thread safety: the functions share no state; concurrent stores of the same key are safe
// (the last rename wins, both files are complete). Loads are safe on untrusted files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "slf/cook/place/sample_points.h"
#include "slf/cook/import/scene.h"
#include "slf/cook/bake/slf_bake.h"
#include "slf/core/raw_slf.h"

namespace slf::cook {

// Bump when the file layout or anything that changes baked values (the estimators, the path
// tracer, the BSDFs) changes, so that old entries stop matching.
inline constexpr std::uint32_t kRawSlfCacheVersion = 1;

struct RawSlfCacheKey {
  std::uint64_t high = 0;
  std::uint64_t low = 0;
  std::string hex() const; // 32 lowercase hex digits, high first
  bool operator==(const RawSlfCacheKey&) const = default;
};

// The key of the RawSlf that bake_slf(EmbreeScene(scene), ..., samples, params) produces.
// Pure; any thread.
RawSlfCacheKey raw_slf_cache_key(const Scene& scene, const ObjectSamples& samples, const BakeParams& params);

// DIR/<key hex>.rawslf
std::filesystem::path raw_slf_cache_path(const std::filesystem::path& dir, const RawSlfCacheKey& key);

// Writes `slf` under `key` (creating `dir` if needed). Throws std::runtime_error naming the
// file when it cannot be written, std::invalid_argument when the RawSlf's planes do not have
// n * m1 * m2 values or its name is longer than 4096 bytes.
void store_raw_slf(const std::filesystem::path& dir, const RawSlfCacheKey& key, const RawSlf& slf);

struct RawSlfCacheLoad {
  std::optional<RawSlf> slf;   // present on a hit
  std::string miss_reason;     // on a miss: why ("no entry", "truncated ...", "checksum ...")
};

// Looks `key` up. A missing, truncated, oversized or corrupt file is a miss with a reason,
// never an exception or a crash (only std::bad_alloc can escape).
RawSlfCacheLoad load_raw_slf(const std::filesystem::path& dir, const RawSlfCacheKey& key);
// The same for one entry named by its path (slf-eval --input evaluates a baked object from it).
RawSlfCacheLoad load_raw_slf_file(const std::filesystem::path& path);

} // namespace slf::cook
