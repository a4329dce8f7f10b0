// SPDX-License-Identifier: Apache-2.0
// Every sample model of ../shared/data/gltf-samples imports; variants of one model agree;
// lights, cameras, emissive materials and tangents come out as the files say.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "gltf_test_util.h"
#include "slf/cook/import/gltf_import.h"
#include "slf/cook/import/metal_ior.h"
#include "slf/math/tangent_frame.h"

namespace slf::cook {
namespace {

using namespace slf::cook::testing;

// Main files of the sample collection (README.md's table), relative to the samples folder.
const char* const kSampleFiles[] = {
    "Box/glTF/Box.gltf",
    "Box/glTF-Binary/Box.glb",
    "Box/glTF-Draco/Box.gltf",
    "Box/glTF-Embedded/Box.gltf",
    "BoxDracoGLB/glTF-Binary-Draco/Box_Draco.glb",
    "BoxTextured/glTF/BoxTextured.gltf",
    "BoxTextured/glTF-Binary/BoxTextured.glb",
    "BoxTextured/glTF-Embedded/BoxTextured.gltf",
    "BoxVertexColors/glTF/BoxVertexColors.gltf",
    "BoxVertexColors/glTF-Binary/BoxVertexColors.glb",
    "Cameras/glTF/Cameras.gltf",
    "Cameras/glTF-Embedded/Cameras.gltf",
    "Cube/glTF/Cube.gltf",
    "Duck/glTF/Duck.gltf",
    "Duck/glTF-Binary/Duck.glb",
    "Duck/glTF-Draco/Duck.gltf",
    "Duck/glTF-Embedded/Duck.gltf",
    "EmissiveStrengthTest/glTF/EmissiveStrengthTest.gltf",
    "EmissiveStrengthTest/glTF-Binary/EmissiveStrengthTest.glb",
    "MetalRoughSpheresNoTextures/glTF/MetalRoughSpheresNoTextures.gltf",
    "MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb",
    "MultiUVTest/glTF/MultiUVTest.gltf",
    "MultiUVTest/glTF-Binary/MultiUVTest.glb",
    "MultiUVTest/glTF-Embedded/MultiUVTest.gltf",
    "SimpleMeshes/glTF/SimpleMeshes.gltf",
    "SimpleMeshes/glTF-Embedded/SimpleMeshes.gltf",
    "SphereLights/glTF/sphere_lights.gltf",
    "Suzanne/glTF/Suzanne.gltf",
    "TextureCoordinateTest/glTF/TextureCoordinateTest.gltf",
    "TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb",
    "TextureCoordinateTest/glTF-Embedded/TextureCoordinateTest.gltf",
    "Triangle/glTF/Triangle.gltf",
    "Triangle/glTF-Embedded/Triangle.gltf",
    "TriangleWithoutIndices/glTF/TriangleWithoutIndices.gltf",
    "TriangleWithoutIndices/glTF-Embedded/TriangleWithoutIndices.gltf",
};

bool finite3(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The Scene contract (scene.h) on any imported scene.
void expect_valid(const Scene& s) {
  for (const Mesh& m : s.meshes)
    for (const Primitive& p : m.primitives) {
      SCOPED_TRACE(p.name);
      const std::size_t n = p.positions.size();
      ASSERT_EQ(p.normals.size(), n);
      ASSERT_TRUE(p.tangents.empty() || p.tangents.size() == n);
      ASSERT_TRUE(p.texcoord0.empty() || p.texcoord0.size() == n);
      ASSERT_TRUE(p.texcoord1.empty() || p.texcoord1.size() == n);
      ASSERT_EQ(p.indices.size() % 3, 0u);
      ASSERT_GT(p.indices.size(), 0u);
      for (std::uint32_t i : p.indices) ASSERT_LT(i, n);
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_TRUE(finite3(p.positions[i]));
        ASSERT_NEAR(glm::length(p.normals[i]), 1.0f, 1e-4f);
        if (!p.tangents.empty()) {
          ASSERT_NEAR(glm::length(glm::vec3(p.tangents[i])), 1.0f, 1e-4f);
          ASSERT_NEAR(glm::dot(glm::vec3(p.tangents[i]), p.normals[i]), 0.0f, 1e-4f);
          ASSERT_EQ(std::abs(p.tangents[i].w), 1.0f);
        }
      }
      ASSERT_GE(p.material, 0);
      ASSERT_LT(static_cast<std::size_t>(p.material), s.materials.size());
    }
  for (const Material& m : s.materials)
    for (const TextureRef* t : {&m.base_color_texture, &m.metallic_roughness_texture, &m.normal_texture, &m.emissive_texture})
      if (t->present()) {
        ASSERT_LT(static_cast<std::size_t>(t->image), s.images.size());
      }
  for (const Image& im : s.images) ASSERT_EQ(im.rgba.size(), static_cast<std::size_t>(im.width) * im.height * 4);
  EXPECT_TRUE(s.has_light());
}

class GltfSampleFile : public ::testing::TestWithParam<const char*> {};

TEST_P(GltfSampleFile, Imports) {
  const fs::path path = samples_dir() / GetParam();
  const auto start = std::chrono::steady_clock::now();
  const Scene s = import_gltf(path);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("import_ms", std::to_string(ms));
  std::printf("  %-70s %8.1f ms  %zu meshes, %zu triangles, %zu images, %zu warnings\n", GetParam(), ms, s.meshes.size(),
              s.stats.triangles, s.images.size(), s.warnings.size());
  EXPECT_GT(s.stats.triangles, 0u);
  expect_valid(s);
}

INSTANTIATE_TEST_SUITE_P(Gltf, GltfSampleFile, ::testing::ValuesIn(kSampleFiles), [](const auto& info) {
  std::string name = info.param;
  name = name.substr(0, name.rfind('.'));
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

// The triangles of a scene as sorted corner-position triples (each triangle rotated so its
// smallest corner comes first, keeping the winding), for comparing variants of one model.
struct Geometry {
  std::vector<std::array<glm::vec3, 3>> triangles;
  glm::vec3 lo{1e30f}, hi{-1e30f};
  double area = 0.0;
};

Geometry geometry(const Scene& s) {
  Geometry g;
  const auto less = [](glm::vec3 a, glm::vec3 b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); };
  for (const Mesh& m : s.meshes)
    for (const Primitive& p : m.primitives)
      for (std::size_t t = 0; t < p.indices.size(); t += 3) {
        std::array<glm::vec3, 3> tri{p.positions[p.indices[t]], p.positions[p.indices[t + 1]], p.positions[p.indices[t + 2]]};
        const auto first = std::min_element(tri.begin(), tri.end(), less) - tri.begin();
        std::rotate(tri.begin(), tri.begin() + first, tri.end());
        g.triangles.push_back(tri);
        for (const glm::vec3& v : tri) {
          g.lo = glm::min(g.lo, v);
          g.hi = glm::max(g.hi, v);
        }
        g.area += 0.5 * glm::length(glm::cross(tri[1] - tri[0], tri[2] - tri[0]));
      }
  return g;
}

TEST(GltfSamples, BoxVariantsHaveTheSameGeometry) {
  const Geometry plain = geometry(import_gltf(samples_dir() / "Box/glTF/Box.gltf"));
  ASSERT_EQ(plain.triangles.size(), 12u);
  // Draco quantizes positions (Box: 11 bits over a unit cube, i.e. ~5e-4); exact elsewhere.
  for (const auto& [file, tolerance] : std::vector<std::pair<const char*, float>>{{"Box/glTF-Binary/Box.glb", 0.0f},
                                                                           {"Box/glTF-Embedded/Box.gltf", 0.0f},
                                                                           {"Box/glTF-Draco/Box.gltf", 2e-3f},
                                                                           {"BoxDracoGLB/glTF-Binary-Draco/Box_Draco.glb", 2e-3f}}) {
    const float tol = tolerance; // captured below: clang 14 cannot capture a structured binding
    SCOPED_TRACE(file);
    const Geometry g = geometry(import_gltf(samples_dir() / file));
    ASSERT_EQ(g.triangles.size(), plain.triangles.size());
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(g.lo[c], plain.lo[c], tol);
      EXPECT_NEAR(g.hi[c], plain.hi[c], tol);
    }
    EXPECT_NEAR(g.area, plain.area, 1e-2 * plain.area + 12 * tol);
    // Every triangle of the variant matches one of the plain file's (same winding) within tol.
    for (const auto& t : g.triangles) {
      const bool found = std::any_of(plain.triangles.begin(), plain.triangles.end(), [&](const auto& u) {
        for (int k = 0; k < 3; ++k)
          if (glm::length(t[static_cast<std::size_t>(k)] - u[static_cast<std::size_t>(k)]) > 2 * tol + 1e-6f) return false;
        return true;
      });
      EXPECT_TRUE(found) << "triangle (" << t[0].x << "," << t[0].y << "," << t[0].z << ") has no match";
    }
  }
}

TEST(GltfSamples, DuckDracoMatchesPlain) {
  const Geometry plain = geometry(import_gltf(samples_dir() / "Duck/glTF/Duck.gltf"));
  const Geometry draco = geometry(import_gltf(samples_dir() / "Duck/glTF-Draco/Duck.gltf"));
  EXPECT_EQ(draco.triangles.size(), plain.triangles.size());
  const float extent = glm::length(plain.hi - plain.lo);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(draco.lo[c], plain.lo[c], 2e-3f * extent);
    EXPECT_NEAR(draco.hi[c], plain.hi[c], 2e-3f * extent);
  }
  EXPECT_NEAR(draco.area, plain.area, 1e-2 * plain.area);
}

// Generated tangents follow the same convention as the exporters' TANGENT attributes: on the
// samples that ship tangents, regenerating them (by dropping TANGENT) gives the same
// handedness almost everywhere and nearly the same direction. (MultiUVTest is left out: its
// TANGENT is +dP/du of TEXCOORD_0 on three faces and -dP/du on the other three, with w = +1
// everywhere, so it is no reference for either convention.)
TEST(GltfSamples, GeneratedTangentsAgreeWithFileTangents) {
  for (const char* file : {"Cube/glTF/Cube.gltf", "Suzanne/glTF/Suzanne.gltf"}) {
    SCOPED_TRACE(file);
    const fs::path path = samples_dir() / file;
    const Scene with = import_gltf(path);
    // The same file with TANGENT removed from every primitive, written beside a copy of its
    // resources in a temp folder.
    const fs::path dir = fs::temp_directory_path() / ("slf_gltf_tangents_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& entry : fs::directory_iterator(path.parent_path())) fs::copy(entry.path(), dir / entry.path().filename());
    std::ifstream in(path);
    json doc = json::parse(in);
    for (auto& mesh : doc["meshes"])
      for (auto& prim : mesh["primitives"]) prim["attributes"].erase("TANGENT");
    std::ofstream(dir / "no_tangents.gltf") << doc.dump();
    const Scene without = import_gltf(dir / "no_tangents.gltf");
    fs::remove_all(dir);

    std::size_t same_sign = 0, total = 0;
    double cos_sum = 0.0;
    ASSERT_EQ(with.meshes.size(), without.meshes.size());
    for (std::size_t m = 0; m < with.meshes.size(); ++m)
      for (std::size_t p = 0; p < with.meshes[m].primitives.size(); ++p) {
        const Primitive& a = with.meshes[m].primitives[p];
        const Primitive& b = without.meshes[m].primitives[p];
        ASSERT_EQ(a.tangents.size(), b.tangents.size());
        for (std::size_t i = 0; i < a.tangents.size(); ++i) {
          ++total;
          same_sign += a.tangents[i].w == b.tangents[i].w;
          cos_sum += glm::dot(glm::vec3(a.tangents[i]), glm::vec3(b.tangents[i]));
        }
      }
    ASSERT_GT(total, 0u);
    EXPECT_GT(static_cast<double>(same_sign) / total, 0.95);
    EXPECT_GT(cos_sum / total, 0.9);
  }
}

TEST(GltfSamples, SphereLightsHasPunctualLights) {
  const Scene s = import_gltf(samples_dir() / "SphereLights/glTF/sphere_lights.gltf");
  EXPECT_EQ(s.lights.size(), 4u);
  EXPECT_FALSE(s.environment.is_default_sky);
  for (const PunctualLight& l : s.lights) {
    EXPECT_TRUE(finite3(l.position));
    EXPECT_NEAR(glm::length(l.direction), 1.0f, 1e-5f);
    EXPECT_GE(l.intensity, 0.0f);
  }
}

TEST(GltfSamples, EmissiveStrengthGivesAreaLights) {
  const Scene s = import_gltf(samples_dir() / "EmissiveStrengthTest/glTF/EmissiveStrengthTest.gltf");
  ASSERT_FALSE(s.area_lights.empty());
  float strongest = 0.0f;
  for (const AreaLight& a : s.area_lights) {
    EXPECT_TRUE(s.meshes[static_cast<std::size_t>(a.mesh)].primitives[static_cast<std::size_t>(a.primitive)].area_light);
    EXPECT_GT(a.area, 0.0f);
    strongest = std::max(strongest, a.emission.x + a.emission.y + a.emission.z);
  }
  EXPECT_GT(strongest, 3.0f); // emissiveStrength > 1 somewhere
  EXPECT_FALSE(s.environment.is_default_sky);
}

TEST(GltfSamples, UnlitSceneGetsTheDefaultSky) {
  const Scene s = import_gltf(samples_dir() / "Box/glTF/Box.gltf");
  EXPECT_TRUE(s.environment.is_default_sky);
  EXPECT_EQ(s.environment.kind, Environment::Kind::constant);
  EXPECT_EQ(s.environment.color, glm::vec3(kDefaultSkyRadiance));
  EXPECT_TRUE(std::any_of(s.warnings.begin(), s.warnings.end(),
                          [](const ImportWarning& w) { return w.code == ImportWarningCode::default_sky; }));

  ImportOptions o;
  o.environment = ImportOptions::EnvironmentOverride{glm::vec3(0.25f, 0.5f, 1.0f), {}, glm::vec3(1.0f)};
  const Scene t = import_gltf(samples_dir() / "Box/glTF/Box.gltf", o);
  EXPECT_FALSE(t.environment.is_default_sky);
  EXPECT_EQ(t.environment.color, glm::vec3(0.25f, 0.5f, 1.0f));
}

TEST(GltfSamples, CamerasArePlacedByTheirNodes) {
  const Scene s = import_gltf(samples_dir() / "Cameras/glTF/Cameras.gltf");
  ASSERT_EQ(s.cameras.size(), 2u);
  bool perspective = false, ortho = false;
  for (const Camera& c : s.cameras) {
    perspective |= !c.orthographic && c.yfov > 0.0f;
    ortho |= c.orthographic && c.xmag > 0.0f;
    EXPECT_NEAR(glm::length(c.forward()), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(c.forward(), c.up()), 0.0f, 1e-5f);
  }
  EXPECT_TRUE(perspective && ortho);
}

TEST(GltfSamples, TexturedBoxDecodesItsImage) {
  const Scene s = import_gltf(samples_dir() / "BoxTextured/glTF-Binary/BoxTextured.glb");
  ASSERT_EQ(s.images.size(), 1u);
  EXPECT_GT(s.images[0].width, 0);
  const Material& m = s.materials.at(0);
  ASSERT_TRUE(m.base_color_texture.present());
  EXPECT_TRUE(m.base_color_texture.srgb);
  // sRGB 188/255 is linear ~0.5: fetch() decodes exactly.
  Image probe;
  probe.width = probe.height = 1;
  probe.rgba = {188, 188, 188, 255};
  EXPECT_NEAR(probe.fetch(0, 0, true).x, 0.5029f, 1e-3f);
  EXPECT_NEAR(probe.fetch(0, 0, false).x, 188.0f / 255.0f, 1e-6f);
}

TEST(GltfSamples, MetalPresetsMatchTheTable) {
  // F0 values printed in METAL_IOR.md for the 650/550/450 nm rows.
  const auto gold = find_metal_ior("gold");
  const auto silver = find_metal_ior("silver");
  const auto gold_pbrt = find_metal_ior("gold-pbrt");
  ASSERT_TRUE(gold && silver && gold_pbrt);
  const glm::vec3 fg = conductor_f0(gold->eta, gold->k), fs_ = conductor_f0(silver->eta, silver->k);
  const glm::vec3 fp = conductor_f0(gold_pbrt->eta, gold_pbrt->k);
  EXPECT_NEAR(fg.x, 0.967f, 2e-3f);
  EXPECT_NEAR(fg.y, 0.842f, 2e-3f);
  EXPECT_NEAR(fg.z, 0.363f, 2e-3f);
  EXPECT_NEAR(fs_.x, 0.990f, 2e-3f);
  EXPECT_NEAR(fs_.z, 0.975f, 2e-3f);
  EXPECT_NEAR(fp.y, 0.847f, 2e-3f);
  EXPECT_FALSE(find_metal_ior("Gold"));
}

} // namespace
} // namespace slf::cook
