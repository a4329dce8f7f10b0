// SPDX-License-Identifier: Apache-2.0
// The small cooked scene the rendering tests share (scene_render_test.cpp, image_psnr_test.cpp):
// a glossy floor with UVs and a gold box without, under one spherical light, cooked per method.
#pragma once

#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "cooker/import/gltf_test_util.h"
#include "slf/cook/cook/cook.h"

namespace slf::view::testing {

namespace fs = std::filesystem;

// A glossy floor (texel placement through TEXCOORD_0, no TANGENT: the importer generates them
// and the cooked glTF carries them) and a box without UVs (vertex placement, normal-only
// frames) under a spherical light.
inline fs::path write_scene(const fs::path& dir, bool with_box = true, double floor_roughness = 0.3) {
  using cook::testing::GltfBuilder;
  using cook::testing::kUShort;
  using nlohmann::json;
  GltfBuilder b;
  const int fp = b.floats({-1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1}, "VEC3", 3);
  const int fn = b.floats({0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0}, "VEC3", 3);
  const int fu = b.floats({0, 0, 1, 0, 1, 1, 0, 1}, "VEC2", 2);
  const int fi = b.accessor(b.view(std::vector<std::uint16_t>{0, 2, 1, 0, 3, 2}), kUShort, 6, "SCALAR");
  b.mesh_node({{"attributes", {{"POSITION", fp}, {"NORMAL", fn}, {"TEXCOORD_0", fu}}}, {"indices", fi}, {"material", 0}},
              {{"name", "Floor"}});
  std::vector<float> box;
  for (int i = 0; i < 8; ++i) {
    box.push_back((i & 1) ? 0.3f : -0.3f);
    box.push_back((i & 2) ? 0.5f : 0.0f);
    box.push_back((i & 4) ? 0.3f : -0.3f);
  }
  const std::vector<std::uint16_t> faces{0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1,
                                         2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3};
  const int bp = b.floats(box, "VEC3", 3);
  const int bi = b.accessor(b.view(faces), kUShort, faces.size(), "SCALAR");
  if (with_box) b.mesh_node({{"attributes", {{"POSITION", bp}}}, {"indices", bi}, {"material", 1}}, {{"name", "Box"}});
  b.doc["materials"] = json::array(
      {json{{"name", "Glossy"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.6, 0.5, 0.4, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", floor_roughness}}}},
       json{{"name", "Gold"}, {"extras", {{"slf_conductor", "gold"}}}, {"pbrMetallicRoughness", {{"metallicFactor", 1.0}, {"roughnessFactor", 0.4}}}}});
  b.doc["extensionsUsed"] = json::array({"KHR_lights_punctual"});
  b.doc["extensions"] = {{"KHR_lights_punctual", {{"lights", json::array({json{{"type", "point"}, {"intensity", 6.0}, {"extras", {{"radius", 0.1}}}}})}}}};
  b.doc["nodes"].push_back({{"name", "Lamp"}, {"translation", {0.4, 1.3, 0.3}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  b.doc["scenes"][0]["nodes"].push_back(b.doc["nodes"].size() - 1);
  return b.write(dir, "scene");
}

// The bake and cook settings: tiny, or `fine` (16 x 16 texels, 32 x 16 directions of 2 x 2
// strata, 128 incident samples, t = 8/4/4) where the image has to resemble the path-traced one
// (at 16 x 8 directions of one stratum a narrow highlight aliases into spurious ones).
struct CookQuality {
  bool fine = false;
  bool with_box = true;
  double floor_roughness = 0.3;
  std::optional<Method> box_method{}; // the box's own method (a mixed asset), else the cook's
};

class SceneRenderTest : public cook::testing::TempDirTest {
protected:
  // Cooks the scene once per method into dir_/out.
  fs::path cook(Method method, CookQuality q = {}) {
    const fs::path scene = write_scene(dir_ / "in", q.with_box, q.floor_roughness);
    cook::CookSettings s;
    s.scene = scene;
    s.output_dir = dir_ / "out";
    s.methods = {method};
    s.clusters = 2;
    s.exemplars = 4;
    s.sparsity = std::array<std::uint32_t, 3>{4, 2, 2};
    s.placement.resolution = 8;
    s.bake.m1 = 8;
    s.bake.m2 = 4;
    s.bake.cell_strata = 1;
    s.bake.incident_samples = 8;
    s.bake.max_bounces = 2;
    if (q.fine) {
      s.exemplars = 8;
      s.sparsity = std::array<std::uint32_t, 3>{8, 4, 4};
      s.placement.resolution = 16;
      s.bake.m1 = 32;
      s.bake.m2 = 16;
      s.bake.cell_strata = 2;
      s.bake.incident_samples = 128;
    }
    if (q.box_method) s.objects["Box"].method = *q.box_method;
    s.threads = 2;
    cook::cook_scene(s);
    return dir_ / "out" / "scene.gltf";
  }
};

} // namespace slf::view::testing
