// SPDX-License-Identifier: Apache-2.0
// Levels of detail of an encoded plane (DESIGN.md, "Insights worth using"): coefficients are
// stored in LOD order (encoded_plane.h), so LOD level l keeps the first ceil(T / 2^l) of
// every HRDF, T the plane's coefficient budget: its largest per-HRDF coefficient count (t,
// CPCA's k components, SH's basis functions; less where CEOB's epsilon stopped every HRDF
// early). Level 0
// is the full plane; each further level halves the coefficient budget, like a mip level
// halves the texels. In the .slf asset a level is a prefix of every coefficient section
// (docs/format.md, "Coefficients, rank-major, and the LOD table"), so a streamer that has read
// the first ceil(T / 2^l) rank layers can decode level l.
#pragma once

#include <cstddef>
#include <cstdint>

#include "slf/core/encoded_plane.h"

namespace slf {

// ceil(budget / 2^level), at least 1; level >= 0 (levels beyond 31 give 1).
constexpr std::uint32_t lod_coefficients(std::uint32_t budget, int level) {
  if (budget == 0) return 1;
  if (level <= 0) return budget;
  if (level >= 32) return 1;
  const std::uint64_t step = std::uint64_t{1} << level;
  const auto kept = static_cast<std::uint32_t>((budget + step - 1) / step);
  return kept == 0 ? 1 : kept;
}

// The number of distinct levels a budget has: levels 0 .. lod_level_count(T) - 1 keep
// different numbers of coefficients, the next level would keep 1 again (floor(log2 T) + 1;
// 1 for T <= 1).
constexpr int lod_level_count(std::uint32_t budget) {
  int levels = 1;
  while (budget > 1) {
    budget = (budget + 1) / 2;
    ++levels;
  }
  return levels;
}

// The level to draw an object at, picked the way a GPU picks a mip level: one level coarser
// for every halving of the screen pixels per texel. `texels_across` is the object's sample
// grid across (a texel grid's larger side; the square root of a vertex count), `pixels_across`
// its projected size on screen; `bias` shifts the choice (positive: coarser). The result is
// floor(log2(texels_across / pixels_across) + bias) clamped to 0 .. levels - 1; an object that
// covers no pixels (pixels_across <= 0, behind the camera) gets the coarsest level, and
// non-finite inputs give level 0.
int choose_lod_level(double texels_across, double pixels_across, double bias, int levels);

// T of the comment above: the largest coefficient count of any HRDF (0 for an empty plane).
std::uint32_t lod_budget(const EncodedPlane& plane);

// `plane` with every HRDF's coefficients cut to its first `max_coefficients` (HRDFs that have
// fewer keep all of theirs). Dictionaries, clusters and exemplars are shared unchanged, so the
// result decodes with the same decoders. The result is valid whenever `plane` is.
EncodedPlane truncate_to_lod(const EncodedPlane& plane, std::size_t max_coefficients);

} // namespace slf
