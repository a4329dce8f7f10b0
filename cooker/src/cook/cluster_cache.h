// SPDX-License-Identifier: Apache-2.0
// The clustering cache (internal to the cook): each object's cluster ids per plane, stored under
// a hash of what cluster_object depends on, so that a re-cook that changes only codec
// parameters (k, t, epsilon, the method) loads the clusters instead of running K-Means++ and
// k-medians again (what the editor does on every codec change; docs/cook.md, "Caches").
//
// Key: XXH3-128 over kClusterCacheVersion, the RawSlf's cache key, tau as used, each plane's
// subsampling and the seed (encode_object.h: the ids depend on nothing else). File:
// DIR/<32 hex digits>.clusters, written atomically: "SLFCLUS1", then per plane its HRDF count
// (u64) and one u32 id per HRDF, then the XXH3-64 of everything before it. A missing, short,
// corrupt or mismatching file (an id not below tau, another HRDF count) is a miss, never an error.
#pragma once

#include <filesystem>
#include <optional>

#include "slf/cook/bake/raw_slf_cache.h"
#include "slf/cook/encode/encode_object.h"

namespace slf::cook::detail {

// Bump when the clustering changes what it computes.
inline constexpr std::uint32_t kClusterCacheVersion = 3; // 2: the L1 distance sums in eight lanes (kmeans.cpp); 3: none keyed by SH's one cluster

RawSlfCacheKey cluster_cache_key(const RawSlfCacheKey& raw, const ObjectEncodeParams& params);
// The cached ids when present and valid for `sizes` HRDFs per plane and `clusters` clusters.
std::optional<ObjectClusters> load_clusters(const std::filesystem::path& dir, const RawSlfCacheKey& key,
                                            const std::array<std::size_t, 3>& sizes, std::size_t clusters);
// Throws std::runtime_error naming the file when it cannot be written.
void store_clusters(const std::filesystem::path& dir, const RawSlfCacheKey& key, const ObjectClusters& clusters);

} // namespace slf::cook::detail
