// SPDX-License-Identifier: Apache-2.0
// Mode and UV-set selection with overlap detection, vertex mode, tangent frames at sample
// points, determinism and option validation (suites PlaceOverlap, PlaceMode, PlaceVertex,
// PlaceFrames, PlaceDeterminism, PlaceOptions).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "place_test_scenes.h"
#include "slf/cook/place/placement.h"
#include "slf/math/tangent_frame.h"

namespace slf::cook {
namespace {

using test::flat_primitive;
using test::lift;
using test::scene_of;

ObjectPlacementReport report_for(const Mesh& m, PlacementMode mode = PlacementMode::automatic) {
  PlacementOptions o;
  o.resolution = 8;
  o.mode = mode;
  PlacementReport rep;
  place_samples(scene_of({m}), o, &rep);
  return rep.objects.at(0);
}

Mesh mesh_from_uv(const std::string& name, const std::vector<glm::vec2>& uv,
                  std::vector<std::uint32_t> indices) {
  Mesh m;
  m.name = name;
  m.primitives.push_back(flat_primitive(lift(uv), uv, {}, std::move(indices)));
  return m;
}

TEST(PlaceOverlap, OverlappingTexcoord0FallsBackToTexcoord1) {
  const ObjectPlacementReport r = report_for(test::overlapping_quad(true));
  EXPECT_EQ(r.kind, PlacementKind::texel_grid);
  EXPECT_EQ(r.reason, "TEXCOORD_1");
  const auto out = place_samples(scene_of({test::overlapping_quad(true)}), PlacementOptions{});
  EXPECT_EQ(out[0].uv_set, 1);
}

TEST(PlaceOverlap, OverlappingTexcoord0AloneGivesVertexMode) {
  const ObjectPlacementReport r = report_for(test::overlapping_quad(false));
  EXPECT_EQ(r.kind, PlacementKind::vertex);
  EXPECT_EQ(r.reason, "vertex: TEXCOORD_0 overlaps in 1 triangle pair");
}

TEST(PlaceOverlap, SharedEdgesAndCornersAreNotOverlaps) {
  // A fan of six triangles around a centre (shared edges), and two triangles touching at a
  // single corner.
  std::vector<glm::vec2> uv{{0.5f, 0.5f}};
  std::vector<std::uint32_t> idx;
  for (int i = 0; i < 6; ++i) {
    const float a = static_cast<float>(i) * 1.0471976f;
    uv.emplace_back(0.5f + 0.4f * std::cos(a), 0.5f + 0.4f * std::sin(a));
  }
  for (std::uint32_t i = 0; i < 6; ++i) idx.insert(idx.end(), {0, 1 + i, 1 + (i + 1) % 6});
  EXPECT_EQ(report_for(mesh_from_uv("Fan", uv, idx)).reason, "TEXCOORD_0 (no overlaps)");
  const std::vector<glm::vec2> corner{{0, 0}, {0.5f, 0}, {0.5f, 0.5f}, {1, 0.5f}, {1, 1}};
  EXPECT_EQ(report_for(mesh_from_uv("Corner", corner, {0, 1, 2, 2, 3, 4})).reason,
            "TEXCOORD_0 (no overlaps)");
  // The unit quad's two triangles share the diagonal.
  EXPECT_EQ(report_for(test::unit_quad()).reason, "TEXCOORD_0 (no overlaps)");
}

TEST(PlaceOverlap, RoundingAcrossASharedEdgeIsNotAnOverlap) {
  // Two triangles whose common edge was quantized apart by 1e-7 (a float UV written twice):
  // the sliver they share is far below the tolerance, 1e-5 of the smaller area.
  const std::vector<glm::vec2> uv{{0.1f, 0.1f}, {0.9f, 0.1f}, {0.5f, 0.9f},
                                  {0.1f, 0.1f - 1e-7f}, {0.5f, 0.0f}, {0.9f, 0.1f + 1e-7f}};
  EXPECT_EQ(report_for(mesh_from_uv("Seam", uv, {0, 1, 2, 3, 4, 5})).reason,
            "TEXCOORD_0 (no overlaps)");
}

TEST(PlaceOverlap, CountsPartialAndContainedOverlaps) {
  // Triangle 1 is triangle 0 shifted by a tenth; triangle 2 is small and inside triangle 0;
  // triangle 3 is far away. Pairs: (0,1), (0,2), (1,2).
  const std::vector<glm::vec2> uv{{0.0f, 0.0f}, {0.5f, 0.0f}, {0.0f, 0.5f},
                                  {0.1f, 0.1f}, {0.6f, 0.1f}, {0.1f, 0.6f},
                                  {0.12f, 0.12f}, {0.15f, 0.12f}, {0.12f, 0.15f},
                                  {0.8f, 0.8f}, {0.9f, 0.8f}, {0.8f, 0.9f}};
  const ObjectPlacementReport r = report_for(
      mesh_from_uv("Messy", uv, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(r.reason, "vertex: TEXCOORD_0 overlaps in 3 triangle pairs");
}

TEST(PlaceOverlap, ZeroAreaUvTrianglesAreUsableAndCovered) {
  // A zero-area UV triangle (all corners at one UV) inside a clean quad's texel: not an
  // overlap, and it still gets placed.
  const std::vector<glm::vec2> uv{{0, 0},       {0.5f, 0},    {0.5f, 1},   {0, 1},
                                  {0.8f, 0.3f}, {0.8f, 0.3f}, {0.8f, 0.3f}};
  std::vector<glm::vec3> pos = lift(uv);
  pos[5] = {0.9f, 0.3f, 0.0f};
  pos[6] = {0.8f, 0.4f, 0.0f};
  Mesh m;
  m.name = "Point";
  m.primitives.push_back(flat_primitive(pos, uv, {}, {0, 1, 2, 0, 2, 3, 4, 5, 6}));
  EXPECT_EQ(report_for(m).reason, "TEXCOORD_0 (no overlaps)");
  PlacementOptions o;
  o.resolution = 8;
  const auto out = place_samples(scene_of({m}), o);
  bool point_sampled = false;
  for (const SamplePoint& p : out[0].points) point_sampled = point_sampled || p.triangle == 2;
  EXPECT_TRUE(point_sampled);
}

TEST(PlaceMode, ReasonsAndForcedModes) {
  EXPECT_EQ(report_for(test::no_uv_mesh()).reason, "vertex: no UVs");
  EXPECT_EQ(report_for(test::unit_quad(), PlacementMode::vertex).reason, "vertex: forced");
  EXPECT_EQ(report_for(test::unit_quad(), PlacementMode::vertex).kind, PlacementKind::vertex);

  // TEXCOORD_1 overlapping, TEXCOORD_0 clean.
  Mesh swapped = test::overlapping_quad(true);
  std::swap(swapped.primitives[0].texcoord0, swapped.primitives[0].texcoord1);
  EXPECT_EQ(report_for(swapped).reason,
            "TEXCOORD_0 (no overlaps; TEXCOORD_1 overlaps in 1 triangle pair)");

  // Wrapping UVs are unusable for a lightmap.
  Mesh wrapped = test::unit_quad("Wrapped");
  wrapped.primitives[0].texcoord0[2] = {1.5f, 1.0f};
  EXPECT_EQ(report_for(wrapped).reason, "vertex: TEXCOORD_0 outside [0, 1] (wraps)");

  // Forced texel mode on a mesh without a usable UV set is an error naming it.
  try {
    report_for(test::no_uv_mesh("NoUVs"), PlacementMode::texel);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'NoUVs'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no UVs"), std::string::npos) << e.what();
  }
}

TEST(PlaceMode, ReportCountsAndFormatting) {
  PlacementOptions o;
  o.resolution = 4;
  o.resolution_overrides["Bare"] = 2; // validated, unused by vertex mode
  PlacementReport rep;
  const auto out = place_samples(scene_of({test::unit_quad(), test::no_uv_mesh()}), o, &rep);
  ASSERT_EQ(rep.objects.size(), 2u);
  EXPECT_EQ(rep.objects[0].samples, out[0].points.size());
  EXPECT_EQ(rep.objects[1].samples, 4u);
  EXPECT_EQ(rep.objects[1].width, 0);
  EXPECT_EQ(format_placement_report(rep),
            "mesh 'Quad': texel 4x4, TEXCOORD_0 (no overlaps): 16 covered + 0 dilated texels, "
            "16 samples\n"
            "mesh 'Bare': vertex: no UVs: 4 samples\n");
}

TEST(PlaceVertex, OnePointPerUsedVertexAtTheVertex) {
  Mesh m = test::no_uv_mesh();
  Primitive second = flat_primitive({{2, 0, 0}, {3, 0, 0}, {2, 1, 0}}, {}, {}, {2, 0, 1});
  m.primitives.push_back(second);
  const Scene s = scene_of({m});
  const auto out = place_samples(s, PlacementOptions{});
  const ObjectSamples& o = out[0];
  EXPECT_EQ(o.kind, PlacementKind::vertex);
  EXPECT_EQ(o.width, 0);
  ASSERT_EQ(o.lookup.size(), 5u + 3u);
  EXPECT_EQ(o.points.size(), 4u + 3u);
  EXPECT_EQ(o.lookup[4], -1); // vertex 4 of primitive 0 is used by no triangle
  std::size_t entry = 0;
  for (std::size_t pi = 0; pi < s.meshes[0].primitives.size(); ++pi) {
    const Primitive& p = s.meshes[0].primitives[pi];
    for (std::size_t v = 0; v < p.positions.size(); ++v, ++entry) {
      const std::int32_t idx = o.lookup[entry];
      if (idx < 0) continue;
      const SamplePoint& sp = o.points[static_cast<std::size_t>(idx)];
      EXPECT_EQ(sp.primitive, static_cast<int>(pi));
      const glm::vec3 x = test::interpolate(p.positions, p, sp);
      EXPECT_EQ(x, p.positions[v]) << "primitive " << pi << " vertex " << v;
    }
  }
}

// Checks the frame of the interpolated normal and tangent at every sample point.
void expect_orthonormal_frames(const Scene& s, const ObjectSamples& o) {
  for (const SamplePoint& sp : o.points) {
    const Primitive& p = test::primitive_of(s, o, sp);
    const glm::vec3 n = test::interpolate(p.normals, p, sp);
    const TangentFrame f = p.tangents.empty()
                               ? frame_from_normal(n)
                               : frame_from_normal_tangent(n, test::interpolate(p.tangents, p, sp));
    EXPECT_NEAR(glm::length(f.t), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::length(f.b), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::length(f.n), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(f.t, f.b), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(f.t, f.n), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(f.b, f.n), 0.0f, 1e-5f);
    EXPECT_GT(glm::dot(f.n, glm::normalize(n)), 1.0f - 1e-5f);
    if (!p.tangents.empty()) {
      const float w = test::interpolate(p.tangents, p, sp).w;
      EXPECT_NEAR(glm::dot(glm::cross(f.t, f.b), f.n), w < 0 ? -1.0f : 1.0f, 1e-5f);
    }
  }
}

TEST(PlaceFrames, OrthonormalTangentFramesAtSamplePoints) {
  // A quad with bent normals and tangents that are not orthogonal to them, one mirrored
  // (w = -1) half, in texel mode; and the UV-less mesh in vertex mode.
  Mesh quad = test::unit_quad();
  Primitive& p = quad.primitives[0];
  p.normals = {glm::normalize(glm::vec3(-0.3f, -0.2f, 1)), glm::normalize(glm::vec3(0.4f, 0, 1)),
               glm::normalize(glm::vec3(0.2f, 0.5f, 1)), glm::vec3(0, 0, 1)};
  p.tangents = {{1, 0, 0.2f, 1}, {0.9f, 0.3f, 0, 1}, {1, -0.2f, 0.1f, -1}, {1, 0, 0, -1}};
  const Scene s = scene_of({quad, test::no_uv_mesh()});
  PlacementOptions o;
  o.resolution = 16;
  const auto out = place_samples(s, o);
  ASSERT_EQ(out[0].kind, PlacementKind::texel_grid);
  ASSERT_EQ(out[1].kind, PlacementKind::vertex);
  expect_orthonormal_frames(s, out[0]);
  expect_orthonormal_frames(s, out[1]);
}

bool identical(const std::vector<ObjectSamples>& a, const std::vector<ObjectSamples>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name || a[i].kind != b[i].kind || a[i].width != b[i].width ||
        a[i].uv_set != b[i].uv_set || a[i].lookup != b[i].lookup ||
        a[i].points.size() != b[i].points.size()) {
      return false;
    }
    for (std::size_t k = 0; k < a[i].points.size(); ++k) {
      const SamplePoint& x = a[i].points[k];
      const SamplePoint& y = b[i].points[k];
      if (x.primitive != y.primitive || x.triangle != y.triangle ||
          std::memcmp(&x.barycentric, &y.barycentric, sizeof(x.barycentric)) != 0) {
        return false;
      }
    }
  }
  return true;
}

TEST(PlaceDeterminism, SameInputSameOutput) {
  const Scene s = scene_of({test::unit_quad(), test::overlapping_quad(true), test::no_uv_mesh()});
  PlacementOptions o;
  o.resolution = 32;
  o.resolution_overrides["Tiled"] = 7;
  const auto a = place_samples(s, o);
  const auto b = place_samples(s, o);
  EXPECT_TRUE(identical(a, b));
  EXPECT_EQ(a[1].width, 7);
  o.resolution_overrides["Tiled"] = 8;
  EXPECT_FALSE(identical(a, place_samples(s, o))); // the comparison can fail
}

void expect_rejected(const Scene& s, const PlacementOptions& o, const std::string& needle1,
                     const std::string& needle2) {
  try {
    place_samples(s, o);
    FAIL() << "expected std::invalid_argument mentioning " << needle1;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle1), std::string::npos) << what;
    EXPECT_NE(what.find(needle2), std::string::npos) << what;
  }
}

TEST(PlaceOptions, BadOptionsAreRejectedNamingTheObject) {
  const Scene s = scene_of({test::unit_quad("Floor"), test::no_uv_mesh("Statue")});
  PlacementOptions o;
  o.resolution = 0;
  expect_rejected(s, o, "'Floor'", " 0 ");
  o.resolution = 8193;
  expect_rejected(s, o, "'Floor'", "8193");
  o.resolution = 16;
  o.resolution_overrides["Statue"] = 9000;
  expect_rejected(s, o, "'Statue'", "9000");
  o.resolution_overrides.clear();
  o.resolution_overrides["Flor"] = 32; // a typo is an error, not silently ignored
  expect_rejected(s, o, "'Flor'", "does not have");
  o.resolution_overrides.clear();
  o.dilation_rings = -1;
  expect_rejected(s, o, "dilation", "-1");
  o.dilation_rings = 2;
  // The bounds themselves are accepted.
  o.resolution_overrides["Floor"] = 1;
  EXPECT_NO_THROW(place_samples(s, o));
  PlacementOptions bad_default;
  bad_default.resolution = -3;
  expect_rejected(scene_of({}), bad_default, "default resolution", "-3");
}

} // namespace
} // namespace slf::cook
