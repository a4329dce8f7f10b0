// SPDX-License-Identifier: Apache-2.0
// Overlap detection in a UV set: a lightmap needs every surface point to own its texels, so a
// UV set in which two triangles cover the same UV region cannot hold a texel grid.
#pragma once

#include <cstddef>
#include <vector>

#include "uv_geometry.h"

namespace slf::cook::place {

// Pairs counted at most; past it the answer is "at least this many" (a tiled TEXCOORD_0 in
// which every triangle maps onto the whole texture would otherwise cost n^2 tests).
inline constexpr std::size_t kMaxCountedOverlaps = 10000;

// The number of unordered triangle pairs whose UV triangles overlap: their intersection has
// an area above 1e-5 of the smaller triangle's area and above 1e-14 (a texel of an
// 8192 x 8192 grid has 1.5e-8). Shared edges and corners give zero area and do not count;
// zero-area triangles never overlap. Stops at kMaxCountedOverlaps. Precondition: all UVs in
// [0, 1] (the bucket grid spans the unit square; outside UVs are clamped into its border).
std::size_t count_uv_overlaps(const std::vector<UvTriangle>& triangles);

} // namespace slf::cook::place
