// SPDX-License-Identifier: Apache-2.0
// The encoding cache (internal to the cook): each object's encoding with one method, stored
// as a one-object .slf under a hash of everything the encoding depends on, so that a re-cook
// with unchanged inputs neither clusters nor encodes (docs/cook.md, "Caches").
//
// Key: XXH3-128 over kEncodingCacheVersion, the .slf format version, the RawSlf's cache key
// (which covers the scene, the samples and the bake), the method, tau as used, and every
// field of every plane's PlaneParams and of EncodeOptions except `threads` (the output does
// not depend on it). File: DIR/<32 hex digits>.enc.slf, written atomically; a load that finds
// a missing, corrupt or mismatching file is a miss, never an error (the reader validates every
// byte). Placement and bake records are not part of the key: the cook sets them afresh.
#pragma once

#include <filesystem>
#include <optional>

#include "slf/cook/encode/encode_object.h"
#include "slf/cook/bake/raw_slf_cache.h"
#include "slf/format/slf_asset.h"

namespace slf::cook::detail {

// Bump when a codec, the clustering or the cached layout changes what an encoding holds.
inline constexpr std::uint32_t kEncodingCacheVersion = 10; // 2: CEOB starts from singular bases; 3: storage scale, atoms by use (issue 8); 4: byte_cost is the format's stored bytes; 5: CPCA by eigensolver, L1 in eight lanes; 6: CEOB cluster means; 7: CEOB refinement, checked SVDs; 8: K-SVD stops on convergence; 9: CEOB polar factors by eigendecomposition; 10: none clustered with SH's one cluster

RawSlfCacheKey encoding_cache_key(const RawSlfCacheKey& raw, const ObjectEncodeParams& params);
std::filesystem::path encoding_cache_path(const std::filesystem::path& dir, const RawSlfCacheKey& key);
// The cached object, when present, valid and named `name`.
std::optional<SlfObject> load_encoding(const std::filesystem::path& dir, const RawSlfCacheKey& key, const std::string& name);
// Throws std::runtime_error naming the file when it cannot be written.
void store_encoding(const std::filesystem::path& dir, const RawSlfCacheKey& key, const SlfObject& object);

} // namespace slf::cook::detail
