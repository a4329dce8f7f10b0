// SPDX-License-Identifier: Apache-2.0
// Geometry import on small hand-written files: node transforms, winding under mirrors,
// topologies, index types, sparse and normalized accessors, generated normals and tangents,
// NaN positions.
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "gltf_test_util.h"
#include "slf/math/tangent_frame.h"

namespace slf::cook {
namespace {

// These files carry no normals; the tests below that check index topology ask for
// area-weighted generation, which keeps the file's vertex sharing (Flat, the default, splits it).
ImportOptions area_weighted() {
  ImportOptions o;
  o.missing_normals = MissingNormals::area_weighted;
  return o;
}

using namespace slf::cook::testing;

class GltfGeometry : public TempDirTest {};

const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

glm::vec3 geometric_normal(const Primitive& p, std::size_t t) {
  const glm::vec3 a = p.positions[p.indices[t * 3]], b = p.positions[p.indices[t * 3 + 1]], c = p.positions[p.indices[t * 3 + 2]];
  return glm::normalize(glm::cross(b - a, c - a));
}

void expect_near(glm::vec3 a, glm::vec3 b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST_F(GltfGeometry, NodeHierarchyComposesTrsAndMatrix) {
  GltfBuilder b;
  const int pos = b.floats(kTriangle, "VEC3", 3);
  // Parent: T(1,2,3) * R(90 degrees about +Z) * S(2); child: matrix translating by (1,0,0).
  const double h = std::sqrt(0.5);
  b.doc["nodes"].push_back({{"translation", {1, 2, 3}}, {"rotation", {0, 0, h, h}}, {"scale", {2, 2, 2}}, {"children", {1}}});
  b.doc["scenes"][0]["nodes"].push_back(0);
  b.mesh_node({{"attributes", {{"POSITION", pos}}}},
              {{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1}}}, false);
  const Scene s = import_gltf(b.write(dir_));
  ASSERT_EQ(s.meshes.size(), 1u);
  const Primitive& p = s.meshes[0].primitives[0];
  // world = T * R * S * M: local (x,y,z) -> (1,2,3) + R(2 * (x+1, y, z)), R(x,y,z) = (-y,x,z).
  expect_near(p.positions[0], {1, 4, 3});
  expect_near(p.positions[1], {1, 6, 3});
  expect_near(p.positions[2], {-1, 4, 3});
  // Generated normal: the rotated +Z is still +Z.
  expect_near(p.normals[0], {0, 0, 1});
}

TEST_F(GltfGeometry, NegativeScaleFlipsWinding) {
  GltfBuilder b;
  const int pos = b.floats(kTriangle, "VEC3", 3);
  const int nrm = b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  const int tan = b.floats({1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}, "VEC4", 4);
  b.mesh_node({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TANGENT", tan}}}}, {{"scale", {-1, 1, 1}}});
  b.mesh_node({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TANGENT", tan}}}}, {{"scale", {1, 1, 1}}});
  const Scene s = import_gltf(b.write(dir_));
  ASSERT_EQ(s.meshes.size(), 2u);
  for (const Mesh& m : s.meshes) {
    const Primitive& p = m.primitives[0];
    const glm::vec3 g = geometric_normal(p, 0);
    EXPECT_GT(glm::dot(g, p.normals[0]), 0.99f) << m.name;
  }
  // The mirrored instance keeps the bitangent (+Y) where the mirror puts it: w flips.
  const Primitive& mirrored = s.meshes[0].primitives[0];
  EXPECT_EQ(mirrored.tangents[0].w, -1.0f);
  expect_near(glm::vec3(mirrored.tangents[0]), {-1, 0, 0});
  const TangentFrame f = frame_from_normal_tangent(mirrored.normals[0], mirrored.tangents[0]);
  expect_near(f.b, {0, 1, 0});
  EXPECT_EQ(s.meshes[1].primitives[0].tangents[0].w, 1.0f);
}

TEST_F(GltfGeometry, NonIndexedStripsAndFans) {
  GltfBuilder b;
  // A unit quad as 4 vertices: 0 (0,0) 1 (1,0) 2 (0,1) 3 (1,1).
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3", 3);
  b.mesh_node({{"attributes", {{"POSITION", pos}}}, {"mode", 5}});                 // strip 0 1 2 3
  const int fan_idx = b.accessor(b.view(std::vector<std::uint16_t>{0, 1, 3, 2}), kUShort, 4, "SCALAR");
  b.mesh_node({{"attributes", {{"POSITION", pos}}}, {"mode", 6}, {"indices", fan_idx}}); // fan around 0
  const int tri = b.floats(kTriangle, "VEC3", 3);
  b.mesh_node({{"attributes", {{"POSITION", tri}}}});                              // non-indexed list
  const Scene s = import_gltf(b.write(dir_), area_weighted());
  ASSERT_EQ(s.meshes.size(), 3u);
  const Primitive& strip = s.meshes[0].primitives[0];
  EXPECT_EQ(strip.indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2})); // glTF 3.7.2.1
  const Primitive& fan = s.meshes[1].primitives[0];
  EXPECT_EQ(fan.indices, (std::vector<std::uint32_t>{1, 3, 0, 3, 2, 0}));
  for (const Primitive* p : {&strip, &fan})
    for (std::size_t t = 0; t < 2; ++t) expect_near(geometric_normal(*p, t), {0, 0, 1});
  EXPECT_EQ(s.meshes[2].primitives[0].indices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST_F(GltfGeometry, EveryIndexTypeAndLinesSkipped) {
  GltfBuilder b;
  const int pos = b.floats(kTriangle, "VEC3", 3);
  const int i8 = b.accessor(b.view(std::vector<std::uint8_t>{2, 0, 1}), kUByte, 3, "SCALAR");
  const int i16 = b.accessor(b.view(std::vector<std::uint16_t>{2, 0, 1}), kUShort, 3, "SCALAR");
  const int i32 = b.accessor(b.view(std::vector<std::uint32_t>{2, 0, 1}), kUInt, 3, "SCALAR");
  for (int idx : {i8, i16, i32}) b.mesh_node({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
  b.mesh_node({{"attributes", {{"POSITION", pos}}}, {"mode", 1}});
  const Scene s = import_gltf(b.write(dir_), area_weighted());
  ASSERT_EQ(s.meshes.size(), 3u);
  for (const Mesh& m : s.meshes) EXPECT_EQ(m.primitives[0].indices, (std::vector<std::uint32_t>{2, 0, 1}));
  ASSERT_TRUE(std::any_of(s.warnings.begin(), s.warnings.end(),
                          [](const ImportWarning& w) { return w.code == ImportWarningCode::skipped_non_triangles; }));
  EXPECT_EQ(s.stats.skipped_primitives, 1u);
}

TEST_F(GltfGeometry, SparseAccessorsAndStrides) {
  GltfBuilder b;
  // Interleaved position (12 bytes) + padding (4 bytes): stride 16.
  const int view = b.view(std::vector<float>{0, 0, 0, 9, 5, 5, 5, 9, 0, 1, 0, 9}, 16);
  const int pos = b.accessor(view, kFloat, 3, "VEC3");
  // Sparse: vertex 1 becomes (1, 0, 0).
  b.doc["accessors"][pos]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", b.view(std::vector<std::uint8_t>{1, 0, 0, 0})}, {"componentType", kUByte}}},
      {"values", {{"bufferView", b.view(std::vector<float>{1, 0, 0})}}}};
  b.mesh_node({{"attributes", {{"POSITION", pos}}}});
  // A sparse accessor without a bufferView starts from zeros.
  const int zeros = b.accessor(-1, kFloat, 3, "VEC3");
  b.doc["accessors"][zeros]["sparse"] = {
      {"count", 2},
      {"indices", {{"bufferView", b.view(std::vector<std::uint16_t>{1, 2})}, {"componentType", kUShort}}},
      {"values", {{"bufferView", b.view(std::vector<float>{1, 0, 0, 0, 1, 0})}}}};
  b.mesh_node({{"attributes", {{"POSITION", zeros}}}});
  const Scene s = import_gltf(b.write(dir_));
  ASSERT_EQ(s.meshes.size(), 2u);
  for (const Mesh& m : s.meshes) {
    const Primitive& p = m.primitives[0];
    expect_near(p.positions[0], {0, 0, 0});
    expect_near(p.positions[1], {1, 0, 0});
    expect_near(p.positions[2], {0, 1, 0});
  }
}

TEST_F(GltfGeometry, NormalizedIntegerTexcoords) {
  GltfBuilder b;
  const int pos = b.floats(kTriangle, "VEC3", 3);
  const int uv8 = b.accessor(b.view(std::vector<std::uint8_t>{0, 255, 255, 0, 128, 64}), kUByte, 3, "VEC2", true);
  const int uv16 = b.accessor(b.view(std::vector<std::int16_t>{-32768, 32767, 16384, 0, -16384, 1}), kShort, 3, "VEC2", true);
  b.mesh_node({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv8}, {"TEXCOORD_1", uv16}}}});
  const Scene s = import_gltf(b.write(dir_));
  const Primitive& p = s.meshes[0].primitives[0];
  ASSERT_EQ(p.texcoord0.size(), 3u);
  ASSERT_EQ(p.texcoord1.size(), 3u);
  EXPECT_FLOAT_EQ(p.texcoord0[0].y, 1.0f);
  EXPECT_FLOAT_EQ(p.texcoord0[2].x, 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(p.texcoord1[0].x, -1.0f); // -32768 clamps to -1 (glTF 3.11)
  EXPECT_FLOAT_EQ(p.texcoord1[0].y, 1.0f);
  EXPECT_FLOAT_EQ(p.texcoord1[1].x, 16384.0f / 32767.0f);
  EXPECT_EQ(p.tangents.size(), 3u); // UVs present: tangents generated
}

// A unit cube as 8 shared corners (smooth) or 24 face vertices (flat), no normals in the file.
std::vector<float> cube_corners() { return {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1}; }
std::vector<std::uint16_t> cube_indices() {
  return {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
}

TEST_F(GltfGeometry, GeneratedNormals) {
  GltfBuilder b;
  const std::vector<float> c = cube_corners();
  const std::vector<std::uint16_t> idx = cube_indices();
  std::vector<float> flat;
  for (std::uint16_t i : idx) flat.insert(flat.end(), {c[i * 3u], c[i * 3u + 1], c[i * 3u + 2]});
  const int flat_pos = b.floats(flat, "VEC3", 3);
  b.mesh_node({{"attributes", {{"POSITION", flat_pos}}}});
  const int shared_pos = b.floats(c, "VEC3", 3);
  const int shared_idx = b.accessor(b.view(idx), kUShort, idx.size(), "SCALAR");
  b.mesh_node({{"attributes", {{"POSITION", shared_pos}}}, {"indices", shared_idx}});
  const fs::path file = b.write(dir_);

  const Scene s = import_gltf(file, area_weighted());
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.stats.generated_normals, 2u);
  // Unshared vertices: every vertex normal is its face's normal, pointing out of the cube.
  const Primitive& f = s.meshes[0].primitives[0];
  for (std::size_t t = 0; t < f.triangle_count(); ++t) {
    const glm::vec3 g = geometric_normal(f, t);
    for (int k = 0; k < 3; ++k) expect_near(f.normals[f.indices[t * 3 + static_cast<std::size_t>(k)]], g);
    const glm::vec3 centre = (f.positions[f.indices[t * 3]] + f.positions[f.indices[t * 3 + 1]] + f.positions[f.indices[t * 3 + 2]]) / 3.0f;
    EXPECT_GT(glm::dot(g, centre - glm::vec3(0.5f)), 0.0f);
  }
  // Shared corners, area-weighted: smooth corner normals pointing outwards, near the diagonal
  // (not on it: a corner lies in one or two triangles of each face, depending on the split).
  const Primitive& sm = s.meshes[1].primitives[0];
  ASSERT_EQ(sm.positions.size(), 8u);
  for (std::size_t i = 0; i < sm.positions.size(); ++i)
    EXPECT_GT(glm::dot(sm.normals[i], glm::normalize(sm.positions[i] - glm::vec3(0.5f))), 0.9f);

  // The glTF spec's flat rule splits the shared corners.
  ImportOptions o;
  o.missing_normals = MissingNormals::flat;
  const Scene fl = import_gltf(file, o);
  const Primitive& sf = fl.meshes[1].primitives[0];
  EXPECT_EQ(sf.positions.size(), idx.size());
  for (std::size_t t = 0; t < sf.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) expect_near(sf.normals[sf.indices[t * 3 + static_cast<std::size_t>(k)]], geometric_normal(sf, t));
}

TEST_F(GltfGeometry, GeneratedTangentsAreOrthonormalWithUvHandedness) {
  GltfBuilder b;
  // A quad in the z = 0 plane, normal +Z; u along +x, v along -y.
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, "VEC3", 3);
  const int nrm = b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  const int idx = b.accessor(b.view(std::vector<std::uint8_t>{0, 1, 2, 0, 2, 3}), kUByte, 6, "SCALAR");
  const int uv = b.floats({0, 1, 1, 1, 1, 0, 0, 0}, "VEC2", 2);        // v grows downwards in space
  const int uv_mirror = b.floats({1, 1, 0, 1, 0, 0, 1, 0}, "VEC2", 2); // u mirrored
  const int uv_rot = b.floats({1, 1, 1, 0, 0, 0, 0, 1}, "VEC2", 2);    // u along -y, v along -x
  for (int t : {uv, uv_mirror, uv_rot})
    b.mesh_node({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", t}}}, {"indices", idx}});
  const Scene s = import_gltf(b.write(dir_));
  ASSERT_EQ(s.meshes.size(), 3u);
  const glm::vec3 expected_t[] = {{1, 0, 0}, {-1, 0, 0}, {0, -1, 0}};
  // The bitangent cross(n, t) * w follows +dP/dv (MikkTSpace on the stored UVs).
  const float expected_w[] = {-1.0f, 1.0f, -1.0f};
  for (std::size_t m = 0; m < 3; ++m) {
    const Primitive& p = s.meshes[m].primitives[0];
    ASSERT_EQ(p.tangents.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      expect_near(glm::vec3(p.tangents[i]), expected_t[m]);
      EXPECT_EQ(p.tangents[i].w, expected_w[m]) << "mesh " << m << " vertex " << i;
      const TangentFrame f = frame_from_normal_tangent(p.normals[i], p.tangents[i]);
      EXPECT_NEAR(glm::dot(f.t, f.b), 0.0f, 1e-6f);
      EXPECT_NEAR(glm::dot(f.t, f.n), 0.0f, 1e-6f);
      EXPECT_NEAR(glm::length(f.b), 1.0f, 1e-6f);
      // The bitangent points towards increasing v.
      const glm::vec2 duv = p.texcoord0[(i + 1) % 4] - p.texcoord0[i];
      const glm::vec3 dp = p.positions[(i + 1) % 4] - p.positions[i];
      if (std::abs(duv.y) > 0.5f) {
        EXPECT_GT(glm::dot(f.b, dp) * duv.y, 0.0f) << "mesh " << m << " vertex " << i;
      }
    }
  }
}

TEST_F(GltfGeometry, NoUvsMeansNoTangents) {
  GltfBuilder b;
  b.mesh_node({{"attributes", {{"POSITION", b.floats(kTriangle, "VEC3", 3)}}}});
  const Scene s = import_gltf(b.write(dir_));
  EXPECT_TRUE(s.meshes[0].primitives[0].tangents.empty());
}

TEST_F(GltfGeometry, NanPositionsDropTrianglesAndAreReported) {
  GltfBuilder b;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, nan, 0, 0, 1, 1, 0, 0, inf, 0}, "VEC3", 3);
  const int idx = b.accessor(b.view(std::vector<std::uint8_t>{0, 1, 2, 0, 3, 2, 1, 4, 2, 5, 4, 1}), kUByte, 12, "SCALAR");
  b.mesh_node({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
  const Scene s = import_gltf(b.write(dir_));
  EXPECT_EQ(s.stats.dropped_nonfinite_triangles, 2u);
  EXPECT_EQ(s.stats.nonfinite_vertices, 2u);
  EXPECT_EQ(s.stats.triangles, 2u);
  const auto w = std::find_if(s.warnings.begin(), s.warnings.end(),
                              [](const ImportWarning& x) { return x.code == ImportWarningCode::dropped_non_finite; });
  ASSERT_NE(w, s.warnings.end());
  EXPECT_NE(w->message.find("2 triangles"), std::string::npos) << w->message;
  for (const glm::vec3& p : s.meshes[0].primitives[0].positions) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
}

TEST_F(GltfGeometry, MaterialConventionsAndLights) {
  GltfBuilder b;
  b.doc["materials"] = {
      {{"name", "Gold"}, {"extras", {{"slf_conductor", "gold"}}}},
      {{"name", "Ring"},
       {"extras", {{"slf_perfect_specular", true}, {"slf_conductor", {{"eta", {0.2, 0.3, 0.4}}, {"k", {3, 2.5, 2}}}}}},
       {"extensions",
        {{"KHR_materials_ior", {{"ior", 1.7}}},
         {"KHR_materials_specular", {{"specularFactor", 0.5}, {"specularColorFactor", {1, 0.5, 0.25}}}},
         {"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}}}},
       {"emissiveFactor", {1, 1, 1}}}};
  b.doc["extensionsUsed"] = {"KHR_materials_ior", "KHR_materials_specular", "KHR_materials_emissive_strength",
                             "KHR_lights_punctual"};
  b.doc["extensions"] = {{"KHR_lights_punctual",
                          {{"lights",
                            {{{"type", "point"}, {"intensity", 10}, {"extras", {{"radius", 0.05}}}},
                             {{"type", "spot"}, {"spot", {{"innerConeAngle", 0.1}, {"outerConeAngle", 0.5}}}}}}}}};
  const int pos = b.floats(kTriangle, "VEC3", 3);
  b.mesh_node({{"attributes", {{"POSITION", pos}}}, {"material", 0}});
  b.mesh_node({{"attributes", {{"POSITION", pos}}}, {"material", 1}});
  b.doc["nodes"].push_back({{"translation", {0, 3, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  b.doc["nodes"].push_back({{"rotation", {-std::sqrt(0.5), 0, 0, std::sqrt(0.5)}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
  b.doc["scenes"][0]["nodes"].push_back(2);
  b.doc["scenes"][0]["nodes"].push_back(3);
  const Scene s = import_gltf(b.write(dir_));
  ASSERT_EQ(s.materials.size(), 2u);
  ASSERT_TRUE(s.materials[0].conductor);
  EXPECT_EQ(s.materials[0].conductor->preset, "gold");
  EXPECT_FLOAT_EQ(s.materials[0].conductor->k.x, 3.5041f);
  const Material& ring = s.materials[1];
  EXPECT_TRUE(ring.perfect_specular);
  EXPECT_EQ(ring.conductor->preset, "custom");
  EXPECT_FLOAT_EQ(ring.ior, 1.7f);
  EXPECT_FLOAT_EQ(ring.specular_factor, 0.5f);
  EXPECT_FLOAT_EQ(ring.specular_color_factor.z, 0.25f);
  EXPECT_EQ(ring.emission(), glm::vec3(4.0f));
  ASSERT_EQ(s.area_lights.size(), 1u);
  EXPECT_NEAR(s.area_lights[0].area, 0.5f, 1e-6f);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].type, LightType::point);
  EXPECT_FLOAT_EQ(s.lights[0].radius, 0.05f);
  expect_near(s.lights[0].position, {0, 3, 0});
  EXPECT_EQ(s.lights[1].type, LightType::spot);
  expect_near(s.lights[1].direction, {0, -1, 0}); // -90 degrees about x turns -Z into -Y
  EXPECT_FALSE(s.environment.is_default_sky);
}

TEST_F(GltfGeometry, LatLongEnvironmentFromHdr) {
  GltfBuilder b;
  b.mesh_node({{"attributes", {{"POSITION", b.floats(kTriangle, "VEC3", 3)}}}});
  const fs::path scene = b.write(dir_);
  // A 2 x 1 flat (not run-length encoded) RGBE image: (1, 0.5, 0.25) and (2, 2, 2).
  std::string hdr = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n";
  hdr += std::string{char(128), char(64), char(32), char(129)} + std::string{char(128), char(128), char(128), char(130)};
  write_text(dir_ / "sky.hdr", hdr);
  ImportOptions o;
  o.environment = ImportOptions::EnvironmentOverride{std::nullopt, dir_ / "sky.hdr", glm::vec3(0.5f)};
  const Scene s = import_gltf(scene, o);
  ASSERT_EQ(s.environment.kind, Environment::Kind::lat_long);
  ASSERT_EQ(s.environment.width, 2);
  ASSERT_EQ(s.environment.height, 1);
  EXPECT_NEAR(s.environment.rgb[0], 1.0f, 1e-6f);
  EXPECT_NEAR(s.environment.rgb[2], 0.25f, 1e-6f);
  EXPECT_NEAR(s.environment.rgb[3], 2.0f, 1e-6f);
  EXPECT_EQ(s.environment.color, glm::vec3(0.5f));
  write_text(dir_ / "sky.png.hdr", "\x89PNG\r\n\x1a\n");
  o.environment->hdr_path = dir_ / "sky.png.hdr";
  expect_import_error(scene, {"environment", "not a Radiance .hdr image"}, o);
}

} // namespace
} // namespace slf::cook
