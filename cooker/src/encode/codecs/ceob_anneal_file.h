// SPDX-License-Identifier: Apache-2.0
// CEOB's annealed pairs on disk (internal to the codec). Annealing is most of CEOB's encoding
// time and does not depend on epsilon (ceob.cpp, AnnealMemo), so with a cache folder the
// annealed pairs of every cluster are also kept there: a later process (the next slf-cook run
// with another epsilon or target, an editor session opened again) finishes from them instead of
// annealing again, which at the paper's scale is most of a cook.
//
// File DIR/<32 hex digits of the memo key>.anneal, written atomically: "SLFANNL2", then u32
// flags (bit 0: black, bit 1: the mean is kept, bit 2: the annealing converged, bit 3: the
// refinement converged), i32 levels, i32 sweeps, f64 binariness, u64 training size, i32
// refinement sweeps, f64 the refined error before and after, u64 and the floats of the start
// pairs, u64 and the floats of the trained pairs (none for a black cluster), little-endian;
// then the XXH3-64 of everything before it. (Version 1, "SLFANNL1", had no refinement fields;
// its entries are misses.) A missing, short, corrupt or mismatching file (another dictionary
// size) is a miss, never an error.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include <xxhash.h>

#include "slf/cook/encode/codecs/ceob.h"

namespace slf::cook::detail {

// What annealing produced for one cluster, before epsilon enters: the singular-basis start and
// the trained pairs, both packed (the mean, then the pairs: the EncodedPlane CEOB layout), and
// the trace. Epsilon (and the peak that makes it absolute) only decide which of the two encodes
// the cluster better and how the pairs are ordered by use (ceob.cpp, finish_training), so every
// epsilon shares one annealing.
struct AnnealedPairs {
  std::vector<float> start, trained; // each the mean, then the pairs
  bool black = false;     // nothing left to encode (all black, or all equal to the mean): start only
  bool mean_kept = false; // the pairs encode the HRDFs less the cluster mean
  CeobTrace trace;
  std::size_t bytes() const { return (start.size() + trained.size()) * sizeof(float) + sizeof(AnnealedPairs); }
};

std::filesystem::path anneal_file_path(const std::filesystem::path& dir, XXH128_hash_t key);

// The entry under `key` when present and valid with dictionaries of `floats` values.
std::optional<AnnealedPairs> load_annealed(const std::filesystem::path& dir, XXH128_hash_t key, std::size_t floats);

// Writes the entry (creating `dir` if needed). Throws std::runtime_error naming the file.
void store_annealed(const std::filesystem::path& dir, XXH128_hash_t key, const AnnealedPairs& pairs);

} // namespace slf::cook::detail
