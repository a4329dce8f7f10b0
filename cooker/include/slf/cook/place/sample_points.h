// SPDX-License-Identifier: Apache-2.0
// Sample placement's output (DESIGN.md: import -> place -> bake): where each HRDF of an
// object is measured. One ObjectSamples per Scene mesh; the bake fills one HRDF per point,
// in `points` order, so RawSlf index i is points[i].
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "slf/format/slf_asset.h"

namespace slf::cook {

// A point on a triangle of a mesh's primitive, in the terms EmbreeScene::point() takes, so
// the bake recovers position, normals, tangent frame and material exactly as a ray hit would.
struct SamplePoint {
  int primitive = -1;           // index into Scene::meshes[mesh].primitives
  std::uint32_t triangle = 0;   // triangle of that primitive
  glm::vec2 barycentric{0.0f};  // Embree's (u, v): p = (1 - u - v) p0 + u p1 + v p2
};

// The kind of placement is the asset's own slf::PlacementKind (slf_asset.h): texel_grid, a
// width x height grid in a lightmap UV set (the paper's regular (u, v) grid), or vertex, one
// HRDF per vertex (the paper's second option, where no usable UV set exists).

struct ObjectSamples {
  std::string name;    // Scene::meshes[mesh].name
  int mesh = -1;       // Scene::meshes index
  PlacementKind kind = PlacementKind::texel_grid;
  int width = 0;       // texel mode: grid size; vertex mode: 0
  int height = 0;
  int uv_set = 0;      // texel mode: 0 = TEXCOORD_0, 1 = TEXCOORD_1
  std::vector<SamplePoint> points;
  // Texel mode: width * height entries, row-major (row 0 at v = 0): the index into `points`
  // of the texel's sample, after dilation every texel a bilinear lookup can touch has one;
  // -1 for texels outside every triangle's footprint. Vertex mode: for each primitive in
  // order, for each of its vertices, the index into `points` (so it has sum of vertex counts
  // entries), -1 for a vertex that no triangle uses.
  std::vector<std::int32_t> lookup;
};

} // namespace slf::cook
