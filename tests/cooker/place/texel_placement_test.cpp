// SPDX-License-Identifier: Apache-2.0
// Texel mode: conservative coverage, sample points on their triangles near their texels, and
// dilation by exact rings (suites PlaceTexel, PlaceDilation).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "place_test_scenes.h"
#include "slf/cook/place/placement.h"

namespace slf::cook {
namespace {

using test::flat_primitive;
using test::lift;
using test::sample_uv;
using test::scene_of;

PlacementOptions texel_options(int res, int rings) {
  PlacementOptions o;
  o.resolution = res;
  o.dilation_rings = rings;
  o.mode = PlacementMode::texel;
  return o;
}

// Own point-in-triangle test (closed), independent of the implementation's.
bool inside(glm::vec2 p, glm::vec2 a, glm::vec2 b, glm::vec2 c) {
  auto cross = [](glm::vec2 o, glm::vec2 x, glm::vec2 y) {
    return (x.x - o.x) * (y.y - o.y) - (x.y - o.y) * (y.x - o.x);
  };
  const float d0 = cross(a, b, p), d1 = cross(b, c, p), d2 = cross(c, a, p);
  const bool neg = d0 < 0 || d1 < 0 || d2 < 0;
  const bool pos = d0 > 0 || d1 > 0 || d2 > 0;
  return !(neg && pos);
}

// An L-shaped chart of three triangles inside [0.2, 0.8]^2, a sliver thinner than a texel at
// v ~ 0.9, and a zero-area triangle lying exactly on the texel boundary v = 0.625 (res 8).
Mesh chart_with_sliver() {
  const std::vector<glm::vec2> uv{{0.2f, 0.2f}, {0.7f, 0.25f}, {0.3f, 0.55f}, {0.75f, 0.5f},
                                  {0.1f, 0.9f},  {0.9f, 0.905f}, {0.5f, 0.9035f},
                                  {0.55f, 0.625f}, {0.95f, 0.625f}, {0.7f, 0.625f}};
  std::vector<glm::vec3> pos = lift(uv);
  pos[9].z = 0.1f; // the zero-area UV triangle still has an area in space
  Mesh m;
  m.name = "Chart";
  m.primitives.push_back(flat_primitive(pos, uv, {}, {0, 1, 2, 1, 3, 2, 4, 5, 6, 7, 8, 9}));
  return m;
}

TEST(PlaceTexel, UnitQuadCoversEveryTexelAtItsCentre) {
  const Scene s = scene_of({test::unit_quad()});
  PlacementReport rep;
  const auto out = place_samples(s, texel_options(8, 2), &rep);
  ASSERT_EQ(out.size(), 1u);
  const ObjectSamples& o = out[0];
  EXPECT_EQ(o.kind, PlacementKind::texel_grid);
  EXPECT_EQ(o.width, 8);
  EXPECT_EQ(o.height, 8);
  EXPECT_EQ(o.uv_set, 0);
  ASSERT_EQ(o.lookup.size(), 64u);
  ASSERT_EQ(o.points.size(), 64u);
  EXPECT_EQ(rep.objects[0].covered_texels, 64u);
  EXPECT_EQ(rep.objects[0].dilated_texels, 0u);
  EXPECT_EQ(rep.objects[0].samples, 64u);
  EXPECT_EQ(rep.objects[0].reason, "TEXCOORD_0 (no overlaps)");
  std::set<std::int32_t> used;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      const std::int32_t idx = o.lookup[static_cast<std::size_t>(y * 8 + x)];
      ASSERT_GE(idx, 0);
      used.insert(idx);
      const glm::vec2 uv = sample_uv(s, o, o.points[static_cast<std::size_t>(idx)]);
      EXPECT_NEAR(uv.x, (x + 0.5f) / 8.0f, 1e-6f);
      EXPECT_NEAR(uv.y, (y + 0.5f) / 8.0f, 1e-6f); // row 0 at v = 0
    }
  }
  EXPECT_EQ(used.size(), 64u); // one sample per covered texel, none shared
}

TEST(PlaceTexel, ResolutionOneIsOneTexel) {
  const auto out = place_samples(scene_of({test::unit_quad()}), texel_options(1, 2));
  ASSERT_EQ(out[0].lookup.size(), 1u);
  EXPECT_EQ(out[0].lookup[0], 0);
  EXPECT_EQ(out[0].points.size(), 1u);
}

TEST(PlaceTexel, EveryTriangleIncludingSliversOwnsATexel) {
  const Scene s = scene_of({chart_with_sliver()});
  for (int res : {8, 16, 64}) {
    const auto out = place_samples(s, texel_options(res, 0));
    std::set<std::uint32_t> owners;
    for (const SamplePoint& p : out[0].points) owners.insert(p.triangle);
    EXPECT_EQ(owners.size(), 4u) << "res " << res;
  }
}

TEST(PlaceTexel, SamplesLieOnTheirTriangleNearTheirTexel) {
  const Scene s = scene_of({chart_with_sliver()});
  const Primitive& prim = s.meshes[0].primitives[0];
  const int res = 16;
  const auto out = place_samples(s, texel_options(res, 0));
  const ObjectSamples& o = out[0];
  const float texel = 1.0f / res;
  std::size_t checked = 0;
  for (int y = 0; y < res; ++y) {
    for (int x = 0; x < res; ++x) {
      const std::int32_t idx = o.lookup[static_cast<std::size_t>(y * res + x)];
      if (idx < 0) continue;
      ++checked;
      const SamplePoint& sp = o.points[static_cast<std::size_t>(idx)];
      EXPECT_EQ(sp.primitive, 0);
      EXPECT_GE(sp.barycentric.x, -1e-6f);
      EXPECT_GE(sp.barycentric.y, -1e-6f);
      EXPECT_LE(sp.barycentric.x + sp.barycentric.y, 1.0f + 1e-6f);
      const glm::vec2 centre((x + 0.5f) * texel, (y + 0.5f) * texel);
      const glm::vec2 uv = sample_uv(s, o, sp);
      // The nearest point of a triangle meeting the texel lies within the texel's
      // circumscribed circle.
      EXPECT_LE(glm::length(uv - centre), 0.70711f * texel + 1e-6f) << x << "," << y;
      // A centre inside some triangle is sampled exactly there.
      bool centre_inside = false;
      for (std::size_t t = 0; t < prim.triangle_count(); ++t) {
        const auto& u = prim.texcoord0;
        centre_inside = centre_inside || inside(centre, u[prim.indices[3 * t]],
                                                u[prim.indices[3 * t + 1]],
                                                u[prim.indices[3 * t + 2]]);
      }
      if (centre_inside) {
        EXPECT_NEAR(uv.x, centre.x, 1e-5f);
        EXPECT_NEAR(uv.y, centre.y, 1e-5f);
      }
    }
  }
  EXPECT_GT(checked, 20u);
}

TEST(PlaceTexel, CoverageIsConservativeNotCentreSampled) {
  // A triangle covering no texel centre at res 4 (all inside texel (1, 1)'s lower-left part
  // and its left neighbour) still covers exactly the texels its footprint meets.
  const std::vector<glm::vec2> uv{{0.2f, 0.26f}, {0.35f, 0.26f}, {0.3f, 0.3f}};
  Mesh m;
  m.name = "Speck";
  m.primitives.push_back(flat_primitive(lift(uv), uv, {}, {0, 1, 2}));
  const auto out = place_samples(scene_of({m}), texel_options(4, 0));
  std::vector<std::size_t> covered;
  for (std::size_t k = 0; k < out[0].lookup.size(); ++k) {
    if (out[0].lookup[k] >= 0) covered.push_back(k);
  }
  EXPECT_EQ(covered, (std::vector<std::size_t>{4, 5})); // row 1, columns 0 and 1
}

// Chebyshev distance of every texel to the nearest covered one (covered = sampled with no
// dilation); large where nothing is covered.
std::vector<int> ring_distance(const std::vector<std::int32_t>& covered_lookup, int res) {
  std::vector<int> d(covered_lookup.size(), 1 << 20);
  for (int y = 0; y < res; ++y) {
    for (int x = 0; x < res; ++x) {
      for (int cy = 0; cy < res; ++cy) {
        for (int cx = 0; cx < res; ++cx) {
          if (covered_lookup[static_cast<std::size_t>(cy * res + cx)] < 0) continue;
          const int c = std::max(std::abs(cx - x), std::abs(cy - y));
          auto& slot = d[static_cast<std::size_t>(y * res + x)];
          slot = std::min(slot, c);
        }
      }
    }
  }
  return d;
}

TEST(PlaceDilation, FillsExactlyTheRingsAroundCoveredTexels) {
  const Scene s = scene_of({chart_with_sliver()});
  const int res = 24;
  const auto base = place_samples(s, texel_options(res, 0));
  const std::vector<int> dist = ring_distance(base[0].lookup, res);
  for (int rings : {1, 2, 3}) {
    PlacementReport rep;
    const auto out = place_samples(s, texel_options(res, rings), &rep);
    const ObjectSamples& o = out[0];
    EXPECT_EQ(o.points.size(), base[0].points.size()) << "dilation adds no points";
    std::size_t dilated = 0;
    for (std::size_t k = 0; k < o.lookup.size(); ++k) {
      if (dist[k] == 0) {
        EXPECT_EQ(o.lookup[k], base[0].lookup[k]);
      } else if (dist[k] <= rings) {
        ASSERT_GE(o.lookup[k], 0) << "texel " << k << " ring " << dist[k];
        ++dilated;
        // The sample comes from an 8-neighbour one ring further in.
        const int x = static_cast<int>(k) % res, y = static_cast<int>(k) / res;
        bool from_neighbour = false;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= res || ny >= res) continue;
            const std::size_t n = static_cast<std::size_t>(ny * res + nx);
            from_neighbour =
                from_neighbour || (dist[n] == dist[k] - 1 && o.lookup[n] == o.lookup[k]);
          }
        }
        EXPECT_TRUE(from_neighbour) << "texel " << k;
      } else {
        EXPECT_EQ(o.lookup[k], -1) << "texel " << k << " ring " << dist[k];
      }
    }
    EXPECT_EQ(rep.objects[0].dilated_texels, dilated);
    EXPECT_EQ(rep.objects[0].covered_texels, base[0].points.size());
  }
}

TEST(PlaceDilation, TakesTheNearestNeighbourSample) {
  // Texel (1, 1) holds triangle A's sample at its centre; texel (2, 2) holds triangle B's,
  // near its lower-left corner. The empty texels (2, 1) and (1, 2) touch both and take B's,
  // which lies nearer their centres, although A comes first in scan order.
  const std::vector<glm::vec2> uv{{1.2f / 4, 1.2f / 4},  {1.8f / 4, 1.2f / 4},
                                  {1.5f / 4, 1.8f / 4},  {2.05f / 4, 2.05f / 4},
                                  {2.3f / 4, 2.05f / 4}, {2.05f / 4, 2.3f / 4}};
  Mesh m;
  m.name = "Pair";
  m.primitives.push_back(flat_primitive(lift(uv), uv, {}, {0, 1, 2, 3, 4, 5}));
  const auto out = place_samples(scene_of({m}), texel_options(4, 1));
  const auto& lookup = out[0].lookup;
  ASSERT_EQ(out[0].points.size(), 2u);
  const std::int32_t a = lookup[1 * 4 + 1], b = lookup[2 * 4 + 2];
  EXPECT_EQ(out[0].points[static_cast<std::size_t>(a)].triangle, 0u);
  EXPECT_EQ(out[0].points[static_cast<std::size_t>(b)].triangle, 1u);
  EXPECT_EQ(lookup[1 * 4 + 2], b);
  EXPECT_EQ(lookup[2 * 4 + 1], b);
  EXPECT_EQ(lookup[0 * 4 + 0], a);
}

TEST(PlaceDilation, BilinearLookupsInsideTrianglesNeverSeeEmptyTexels) {
  const Scene s = scene_of({chart_with_sliver()});
  const Primitive& prim = s.meshes[0].primitives[0];
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  for (int res : {5, 16, 33}) {
    const auto out = place_samples(s, texel_options(res, 1));
    const ObjectSamples& o = out[0];
    for (std::size_t t = 0; t < prim.triangle_count(); ++t) {
      for (int i = 0; i < 200; ++i) {
        float a = uni(rng), b = uni(rng);
        if (a + b > 1.0f) {
          a = 1.0f - a;
          b = 1.0f - b;
        }
        const auto& u = prim.texcoord0;
        const glm::vec2 p = u[prim.indices[3 * t]] * (1.0f - a - b) +
                            u[prim.indices[3 * t + 1]] * a + u[prim.indices[3 * t + 2]] * b;
        // Bilinear filtering with clamp-to-edge reads the 2x2 texels around p - half a texel.
        const glm::vec2 q = p * static_cast<float>(res) - 0.5f;
        const int x0 = static_cast<int>(std::floor(q.x)), y0 = static_cast<int>(std::floor(q.y));
        for (int dy = 0; dy <= 1; ++dy) {
          for (int dx = 0; dx <= 1; ++dx) {
            const int x = std::clamp(x0 + dx, 0, res - 1), y = std::clamp(y0 + dy, 0, res - 1);
            EXPECT_GE(o.lookup[static_cast<std::size_t>(y * res + x)], 0)
                << "res " << res << " triangle " << t << " texel " << x << "," << y;
          }
        }
      }
    }
  }
}

TEST(PlaceTexel, PrimitivesShareOneGrid) {
  // Two primitives of one object, each in its half of the lightmap.
  const std::vector<glm::vec2> left{{0, 0}, {0.5f, 0}, {0.5f, 1}, {0, 1}};
  const std::vector<glm::vec2> right{{0.5f, 0}, {1, 0}, {1, 1}, {0.5f, 1}};
  Mesh m;
  m.name = "Two";
  m.primitives.push_back(flat_primitive(lift(left), left, {}, {0, 1, 2, 0, 2, 3}));
  m.primitives.push_back(flat_primitive(lift(right), right, {}, {0, 1, 2, 0, 2, 3}));
  const auto out = place_samples(scene_of({m}), texel_options(4, 2));
  const ObjectSamples& o = out[0];
  ASSERT_EQ(o.points.size(), 16u);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) {
      const std::int32_t idx = o.lookup[static_cast<std::size_t>(y * 4 + x)];
      ASSERT_GE(idx, 0);
      const SamplePoint& p = o.points[static_cast<std::size_t>(idx)];
      EXPECT_EQ(p.primitive, x < 2 ? 0 : 1);
    }
  }
}

} // namespace
} // namespace slf::cook
