// SPDX-License-Identifier: Apache-2.0
// The JSON cook configuration (`slf-cook --config FILE`; docs/cook.md lists every key). One
// object whose keys mirror the flags, plus per-object overrides:
//
//   {
//     "method": ["ceob", "cpca"], "clusters": 8, "exemplars": 16, "sparsity": [32, 16, 16],
//     "error": 0.0, "train_fraction": 0.5, "angular": "32x16", "resolution": 64, "spp": 256, "lod_levels": 4,
//     "chroma_subsample": false, "cluster_means": true, "placement": "auto", "environment": [1, 1, 1],
//     "seed": 1, "threads": 0, "cache": "cache/", "output": "out/", "report": "report.json",
//     "quiet": false,
//     "objects": { "Floor": { "resolution": 128, "sparsity": [48, 16, 16] } }
//   }
//
// Every key is optional. Unknown keys, wrong types and out-of-range values are errors that
// name the file and the key's path ("objects.Floor.resolution"). Relative paths (cache,
// output, report, an environment .hdr) are relative to the config file's folder, so a
// config works from any working directory. Flags given on the command line override the
// config's values.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "slf/cook/cook/cook.h"

namespace slf::cook {

// What a config sets beyond CookSettings (the CLI's own options).
struct CookCliConfig {
  std::optional<std::filesystem::path> output;
  std::optional<std::filesystem::path> report;
  std::optional<bool> quiet;
};

// Applies the config text (read from `file`, which only names it in errors and anchors
// relative paths) on top of `settings`. Throws CookError (invalid_arguments) with
// file = `file`, where = the key path.
void apply_cook_config(std::string_view json_text, const std::filesystem::path& file, CookSettings& settings,
                       CookCliConfig* cli = nullptr);

// Reads `file` (at most 1 MiB; CookError io when unreadable) and applies it.
void load_cook_config(const std::filesystem::path& file, CookSettings& settings, CookCliConfig* cli = nullptr);

// The config text that apply_cook_config reads back into the same settings: every value that
// changes the cooked bytes (methods, tau, k, t, epsilon, angular, resolution, spp, LOD levels,
// chroma, placement, environment, seed, the per-object table), and from `cli` the output,
// report and quiet keys. Paths (an environment .hdr, the cache, `cli`'s) are written relative
// to `config_dir` where they lie below it, absolute otherwise, since the reader anchors them at
// the config's folder. Not written: threads (the bytes do not depend on it) and the scene.
// What the editor saves (`slf-cook --config FILE` then cooks the same bytes).
std::string cook_config_json(const CookSettings& settings, const std::filesystem::path& config_dir,
                             const CookCliConfig* cli = nullptr);

// "32x16" -> m1 = 32, m2 = 16, each in [1, kMaxAngular]; std::nullopt otherwise.
std::optional<std::pair<int, int>> parse_angular(std::string_view text);

} // namespace slf::cook
