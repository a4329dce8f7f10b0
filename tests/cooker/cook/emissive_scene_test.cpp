// SPDX-License-Identifier: Apache-2.0
// The scene that first broke CEOB (issue 8): a glossy sphere on a Lambert floor, lit only by
// two small emissive spheres. An emitter's HRDFs are nearly one constant matrix, so its clusters
// hold many copies of one HRDF and fewer distinct HRDFs than exemplars. Every method must cook
// it at every tau and k, with finite values, and CEOB must spend no more on the emitters than
// CPCA does.
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cooker/import/gltf_test_util.h"
#include "slf/cook/cook/cook.h"
#include "slf/format/slf_reader.h"

namespace slf::cook {
namespace {

using nlohmann::json;
using testing::GltfBuilder;
using testing::kUShort;
namespace fs = std::filesystem;

// A UV sphere (rings x segments quads) with positions, normals and an equirectangular
// TEXCOORD_0, as a modelling tool exports one.
int uv_sphere(GltfBuilder& b, float radius, int rings, int segments, int material, const std::string& name,
              const std::array<float, 3>& at) {
  std::vector<float> pos, nrm, uv;
  for (int r = 0; r <= rings; ++r) {
    const double theta = std::numbers::pi * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2.0 * std::numbers::pi * s / segments;
      const double n[3] = {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
      for (int c = 0; c < 3; ++c) {
        pos.push_back(static_cast<float>(radius * n[c]));
        nrm.push_back(static_cast<float>(n[c]));
      }
      uv.push_back(static_cast<float>(s) / static_cast<float>(segments));
      uv.push_back(static_cast<float>(r) / static_cast<float>(rings));
    }
  }
  std::vector<std::uint16_t> idx;
  const int row = segments + 1;
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const auto a = static_cast<std::uint16_t>(r * row + s), c = static_cast<std::uint16_t>((r + 1) * row + s);
      if (r != 0) idx.insert(idx.end(), {a, static_cast<std::uint16_t>(a + 1), c});
      if (r != rings - 1) idx.insert(idx.end(), {static_cast<std::uint16_t>(a + 1), static_cast<std::uint16_t>(c + 1), c});
    }
  const int p = b.floats(pos, "VEC3", 3), n = b.floats(nrm, "VEC3", 3), t = b.floats(uv, "VEC2", 2);
  const int i = b.accessor(b.view(idx), kUShort, idx.size(), "SCALAR");
  return b.mesh_node({{"attributes", {{"POSITION", p}, {"NORMAL", n}, {"TEXCOORD_0", t}}}, {"indices", i}, {"material", material}},
                     {{"name", name}, {"translation", {at[0], at[1], at[2]}}});
}

fs::path write_emissive_scene(const fs::path& dir, bool with_receivers) {
  GltfBuilder b;
  if (with_receivers) {
    const int fp = b.floats({-1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1}, "VEC3", 3);
    const int fn = b.floats({0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0}, "VEC3", 3);
    const int fu = b.floats({0, 0, 1, 0, 1, 1, 0, 1}, "VEC2", 2);
    const int fi = b.accessor(b.view(std::vector<std::uint16_t>{0, 2, 1, 0, 3, 2}), kUShort, 6, "SCALAR");
    b.mesh_node({{"attributes", {{"POSITION", fp}, {"NORMAL", fn}, {"TEXCOORD_0", fu}}}, {"indices", fi}, {"material", 0}},
                {{"name", "Floor"}});
    uv_sphere(b, 0.3f, 12, 24, 1, "Glossy", {0.0f, 0.3f, 0.0f});
  }
  uv_sphere(b, 0.08f, 12, 24, 2, "LampA", {0.5f, 0.7f, 0.2f});
  uv_sphere(b, 0.08f, 12, 24, 2, "LampB", {-0.4f, 0.6f, -0.3f});
  b.doc["materials"] = json::array(
      {json{{"name", "Lambert"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.7, 0.7, 0.7, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}}},
       json{{"name", "Glossy"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.2, 0.1, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.2}}}},
       json{{"name", "Emitter"},
            {"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}}},
            {"emissiveFactor", {1.0, 0.9, 0.8}},
            {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 50.0}}}}}}});
  b.doc["extensionsUsed"] = json::array({"KHR_materials_emissive_strength"});
  return b.write(dir, "emissive");
}

CookSettings emissive_settings(const fs::path& scene, const fs::path& out, const fs::path& cache) {
  CookSettings s;
  s.scene = scene;
  s.output_dir = out;
  s.cache_dir = cache;
  s.placement.resolution = 8;
  s.bake.m1 = 16;
  s.bake.m2 = 8;
  s.bake.cell_strata = 1;
  s.bake.incident_samples = 16;
  s.bake.max_bounces = 2;
  s.lod_levels = 2;
  s.write_gltf = false;
  return s;
}

class EmissiveSceneTest : public testing::TempDirTest {};

// Every method at several tau and k (the failing combinations among them); each
// asset validates, and each object's quality is finite and no worse than decoding zeros.
TEST_F(EmissiveSceneTest, EveryMethodCooksEmittersAtEveryTauAndK) {
  const fs::path scene = write_emissive_scene(dir_ / "in", /*with_receivers=*/false);
  for (std::size_t tau : {1u, 2u, 4u}) {
    for (std::uint32_t k : {1u, 2u, 4u, 8u}) {
      SCOPED_TRACE(fmt::format("tau {} k {}", tau, k));
      CookSettings s = emissive_settings(scene, dir_ / fmt::format("out_{}_{}", tau, k), dir_ / "cache");
      s.methods = {Method::ceob, Method::cpca, Method::sh, Method::ksvd};
      s.clusters = tau;
      s.exemplars = k;
      s.sparsity = {std::min(8u, k), std::min(4u, k), std::min(4u, k)}; // K-SVD needs t <= k
      CookReport report;
      ASSERT_NO_THROW(report = cook_scene(s));
      ASSERT_EQ(report.objects.size(), 2u);
      for (const CookObjectReport& o : report.objects)
        for (const CookObjectReport::Encoding& e : o.encodings) {
          SCOPED_TRACE(fmt::format("{} {}", o.name, method_name(e.method)));
          for (const PlaneMetrics& p : e.planes) {
            EXPECT_TRUE(std::isfinite(p.sum_squared_error));
            EXPECT_TRUE(p.psnr_eq5 > 20.0) << p.psnr_eq5; // an emitter is near-constant: easy
          }
          for (int plane = 0; plane < 3; ++plane) {
            EXPECT_GE(e.k_used[plane], 1u);
            EXPECT_LE(e.k_used[plane], e.k[plane]);
          }
        }
      for (Method m : s.methods) {
        const fs::path slf = s.output_dir / fmt::format("emissive.{}.slf", method_name(m));
        EXPECT_TRUE(validate_file(slf).empty()) << slf;
      }
    }
  }
}

// Near-constant HRDFs need one exemplar and a coefficient or two: CEOB spends no more bytes on
// an emitter than CPCA (whose stored mean makes a constant free), at no worse quality than the
// trivial fit; and it says how many exemplars it used.
TEST_F(EmissiveSceneTest, EmittersCostCeobNoMoreThanCpca) {
  const fs::path scene = write_emissive_scene(dir_ / "in", /*with_receivers=*/true);
  CookSettings s = emissive_settings(scene, dir_ / "out", dir_ / "cache");
  s.methods = {Method::ceob, Method::cpca};
  s.clusters = 4;
  s.exemplars = 4;
  s.sparsity = {8, 4, 4};
  s.epsilon = 1e-3; // the error threshold lets near-constant HRDFs drop to few coefficients
  const CookReport report = cook_scene(s);
  ASSERT_EQ(report.objects.size(), 4u);
  for (const CookObjectReport& o : report.objects) {
    if (o.name.rfind("Lamp", 0) != 0) continue;
    SCOPED_TRACE(o.name);
    const auto& ceob = o.encodings[0];
    const auto& cpca = o.encodings[1];
    EXPECT_LE(ceob.total_bytes(), cpca.total_bytes());
    EXPECT_EQ(ceob.k_used[0], 1u) << "an emitter's clusters need one exemplar each";
    EXPECT_GT(ceob.rgb.psnr_eq5, 40.0);
  }
}

// An emitter's HRDFs at fp16: exemplar pairs reconstruct a bright constant only to the rounding
// of their factors, CPCA's stored mean is exact to its own. With cluster means (the default)
// CEOB encodes the lamps less their mean and gains on them; without (the paper's codec, the
// cook setting off) it does not, and nothing else in the cook changes.
TEST_F(EmissiveSceneTest, ClusterMeansLiftTheEmitters) {
  const fs::path scene = write_emissive_scene(dir_ / "in", /*with_receivers=*/true);
  CookSettings s = emissive_settings(scene, dir_ / "out", dir_ / "cache");
  s.methods = {Method::ceob};
  s.clusters = 4;
  s.exemplars = 4;
  s.sparsity = {8, 4, 4};
  const CookReport with = cook_scene(s);
  s.cluster_means = false;
  const CookReport without = cook_scene(s);
  ASSERT_EQ(with.objects.size(), without.objects.size());
  int lamps = 0;
  for (std::size_t o = 0; o < with.objects.size(); ++o) {
    SCOPED_TRACE(with.objects[o].name);
    const double a = with.objects[o].encodings[0].rgb.psnr_eq5, b = without.objects[o].encodings[0].rgb.psnr_eq5;
    EXPECT_GE(a, b - 1e-9) << "cluster means lost quality";
    if (with.objects[o].name.rfind("Lamp", 0) == 0) {
      EXPECT_GT(a, b + 3.0) << "with means " << a << " dB, without " << b << " dB";
      ++lamps;
    }
  }
  EXPECT_GT(lamps, 0);
}

// `--exemplars` sets K-SVD's atoms; where t was not given, K-SVD's t follows it (it needs
// t <= k) instead of failing with the default t = 32 (issue 8).
TEST_F(EmissiveSceneTest, KsvdDefaultSparsityFollowsTheExemplars) {
  const fs::path scene = write_emissive_scene(dir_ / "in", /*with_receivers=*/false);
  CookSettings s = emissive_settings(scene, dir_ / "out", dir_ / "cache");
  s.methods = {Method::ksvd, Method::ceob};
  s.clusters = 2;
  s.exemplars = 4;
  const CookReport report = cook_scene(s);
  for (const CookObjectReport& o : report.objects) {
    EXPECT_EQ(o.encodings[0].sparsity, (std::array<std::uint32_t, 3>{4, 4, 4})) << o.name;
    EXPECT_EQ(o.encodings[1].sparsity, kDefaultSparsity) << o.name; // CEOB keeps the paper's t
  }
  s.sparsity = std::array<std::uint32_t, 3>{8, 4, 4}; // set explicitly, t > k stays an error
  s.methods = {Method::ksvd};
  try {
    cook_scene(s);
    ADD_FAILURE() << "K-SVD with t = 8 > k = 4 was accepted";
  } catch (const CookError& e) {
    EXPECT_NE(std::string(e.what()).find("t <= k"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace slf::cook
