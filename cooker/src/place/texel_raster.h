// SPDX-License-Identifier: Apache-2.0
// Texel-mode placement of one object (placement.h describes the rules): conservative
// rasterization of its UV triangles into a res x res grid, one sample per covered texel,
// then dilation by rings of 8-neighbours.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "slf/cook/place/sample_points.h"
#include "uv_geometry.h"

namespace slf::cook::place {

struct TexelPlacement {
  std::vector<SamplePoint> points;   // in row-major order of their texels
  std::vector<std::int32_t> lookup;  // res * res, row 0 at v = 0, -1 where empty
  std::size_t covered = 0;
  std::size_t dilated = 0;
};

// Preconditions: 1 <= res, 0 <= rings, every UV in [0, 1]. Deterministic.
TexelPlacement place_texels(const std::vector<UvTriangle>& triangles, int res, int rings);

} // namespace slf::cook::place
