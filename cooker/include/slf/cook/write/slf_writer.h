// SPDX-License-Identifier: Apache-2.0
// Writing .slf assets (docs/format.md). The layout itself lives in slf/slf_format.h, shared
// with the runtime's reader; this file only decides what goes where and how it reaches disk.
//
// Output is deterministic: the same asset and options give the same bytes (no timestamps,
// every padding byte zero, zstd run single-threaded at a fixed level; zstd's output is stable
// for a given libzstd version, docs/format.md).
//
// Threading: the functions are reentrant; concurrent writes to different paths are safe, and
// concurrent writes to the same path leave one complete file (each uses its own temporary).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "slf/cook/encode/encode_object.h"
#include "slf/format/slf_asset.h"

namespace slf::cook {

enum class SectionCompression {
  none,      // every section stored as is (all zero-copy)
  zstd,      // every section zstd-compressed (tests, measurements)
  automatic, // dictionaries and coefficient values raw; other sections zstd where it saves
             // at least kAutomaticMinSaving of their bytes
};
// Measured on the Figure 4 sphere (docs/format.md, "Measured sizes"): zstd saves 5-7 % on fp16
// dictionaries and 5-15 % on fp16 coefficient values (their mantissas are close to noise), and
// those are the sections a GPU streamer uploads straight from the mapping; so they stay raw.
// Cluster maps, counts, LOD tables and records shrink by 50-70 %, exemplar ids by ~15 %,
// packed indices by ~7 % (below the threshold, so raw). The sample lookup is treated like a
// cluster map: a runtime expands it once into its own index texture or buffer rather than
// mapping it, so it is compressed whenever that pays (its runs of uncovered texels do).
inline constexpr double kAutomaticMinSaving = 0.125;

struct SlfWriteOptions {
  SectionCompression compression = SectionCompression::automatic;
  int zstd_level = 19; // 1..22; cooking is offline, and decompression speed does not depend on it
};

// The file's bytes. Throws std::invalid_argument, naming the object and plane, when the asset
// cannot be stored losslessly: a plane that fails slf::validate(), a dictionary value or
// coefficient that is not exactly an fp16 value (round with round_to_fp16() first, or encode
// with EncodeOptions::round_to_fp16), a NaN metric, parameter or peak, an unknown placement
// kind, counts beyond the format's 32-bit fields, or a non-empty Placement::lookup whose size
// is not the placement's (width * height texels, or vertex_count) or with an entry outside
// [-1, n) (or planes that disagree on n). SlfObject::rgb.bytes is not stored (the
// reader derives it as the sum of the planes' bytes).
std::vector<std::byte> serialize_slf(const SlfAsset& asset, const SlfWriteOptions& options = {});

// Writes serialize_slf(asset) to `path` atomically: into a new temporary file in the same
// folder, fsync'd, then renamed over `path`. On any failure `path` is untouched (an existing
// file keeps its old contents), the temporary is removed, and it throws std::runtime_error
// "<path>: <what>: <system error>" (or std::invalid_argument from serialize_slf, before any
// file is created). The file gets mode 0644.
void write_slf(const std::filesystem::path& path, const SlfAsset& asset, const SlfWriteOptions& options = {});

// One asset object from encode_object's result and the parameters it ran with: the planes, their
// requested parameters (tau = params.clusters, k, t, epsilon per plane) and the metrics and
// byte costs it measured.
SlfObject make_slf_object(std::string name, const EncodedObject& encoded, const ObjectEncodeParams& params,
                          const Placement& placement, const BakeInfo& bake);

} // namespace slf::cook
