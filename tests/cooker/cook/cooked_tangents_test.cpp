// SPDX-License-Identifier: Apache-2.0
// The cooked glTF carries the tangents the bake used (docs/cook.md, "Tangents"): a primitive with
// NORMAL and UVs but no TANGENT gains the importer's generated tangents as a TANGENT accessor,
// and importing the cooked glTF (as a runtime does) gives bit for bit the world-space tangents
// the bake saw, for every instance, mirrored and non-uniformly scaled ones included, for .gltf,
// .glb and Draco-compressed inputs. Nothing else of the document changes.
#include "slf/cook/cook/cooked_gltf.h"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cooker/import/gltf_test_util.h"
#include "slf/cook/import/gltf_import.h"

namespace slf::cook {
namespace {

using testing::GltfBuilder;
using testing::kUShort;
using nlohmann::json;
namespace fs = std::filesystem;

class CookedTangents : public testing::TempDirTest {
protected:
  // Stages and commits the cooked glTF of `scene_path` (every object cooked) into dir_/out.
  fs::path cook_gltf(const fs::path& scene_path, Scene& scene) {
    scene = import_gltf(scene_path);
    fs::create_directories(dir_ / "out");
    CookedGltfInput in;
    in.scene = &scene;
    in.cooked.assign(scene.meshes.size(), true);
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) in.asset_object.push_back(static_cast<std::uint32_t>(m));
    in.slf_uri = "scene.slf";
    std::vector<StagedFile> staged = stage_cooked_gltf(in, dir_ / "out", scene_path.stem().string());
    for (StagedFile& f : staged) f.commit();
    return staged.front().target();
  }

  // Every primitive's world tangents in `cooked` are the bake's, bit for bit, and none was
  // generated on the way: the runtime reads the same frames the bake used.
  static void expect_same_tangents(const Scene& baked, const Scene& cooked) {
    ASSERT_EQ(baked.meshes.size(), cooked.meshes.size());
    for (std::size_t m = 0; m < baked.meshes.size(); ++m) {
      ASSERT_EQ(baked.meshes[m].primitives.size(), cooked.meshes[m].primitives.size());
      for (std::size_t p = 0; p < baked.meshes[m].primitives.size(); ++p) {
        const Primitive& a = baked.meshes[m].primitives[p];
        const Primitive& b = cooked.meshes[m].primitives[p];
        ASSERT_EQ(a.tangents.size(), b.tangents.size()) << a.name;
        for (std::size_t i = 0; i < a.tangents.size(); ++i)
          ASSERT_EQ(a.tangents[i], b.tangents[i]) << a.name << " vertex " << i;
        EXPECT_EQ(a.normals, b.normals) << a.name;
        EXPECT_TRUE(b.generated_tangents.empty() || a.generated_tangents.empty()) << a.name;
      }
    }
  }
};

// A curved 4x4-vertex grid with NORMAL and TEXCOORD_0 (no TANGENT).
void add_grid(std::vector<float>& pos, std::vector<float>& nrm, std::vector<float>& uv, std::vector<std::uint16_t>& idx) {
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const float x = static_cast<float>(i) / 3.0f - 0.5f, z = static_cast<float>(j) / 3.0f - 0.5f;
      const float y = 0.3f * x * x - 0.2f * z;
      pos.insert(pos.end(), {x, y, z});
      const float nx = -0.6f * x, ny = 1.0f, nz = 0.2f; // the gradient normal of y(x, z)
      const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
      nrm.insert(nrm.end(), {nx / len, ny / len, nz / len});
      uv.insert(uv.end(), {static_cast<float>(i) / 3.0f + 0.1f * z, static_cast<float>(j) / 3.0f});
    }
  for (std::uint16_t j = 0; j < 3; ++j)
    for (std::uint16_t i = 0; i < 3; ++i) {
      const auto v = static_cast<std::uint16_t>(j * 4 + i);
      idx.insert(idx.end(), {v, static_cast<std::uint16_t>(v + 4), static_cast<std::uint16_t>(v + 1),
                             static_cast<std::uint16_t>(v + 1), static_cast<std::uint16_t>(v + 4),
                             static_cast<std::uint16_t>(v + 5)});
    }
}

TEST_F(CookedTangents, GeneratedTangentsTravelInTheCookedGltf) {
  GltfBuilder b;
  std::vector<float> pos, nrm, uv;
  std::vector<std::uint16_t> idx;
  add_grid(pos, nrm, uv, idx);
  const int p = b.floats(pos, "VEC3", 3), n = b.floats(nrm, "VEC3", 3), t = b.floats(uv, "VEC2", 2);
  const int i = b.accessor(b.view(idx), kUShort, idx.size(), "SCALAR");
  // Mesh 0, instanced by a rotated, non-uniformly scaled node and by a mirroring one.
  b.mesh_node({{"attributes", {{"POSITION", p}, {"NORMAL", n}, {"TEXCOORD_0", t}}}, {"indices", i}},
              {{"name", "Skewed"}, {"rotation", {0.2, 0.3, 0.1, 0.927362}}, {"scale", {2.0, 0.5, 1.0}}});
  b.doc["nodes"].push_back({{"name", "Mirrored"}, {"mesh", 0}, {"scale", {-1.0, 1.0, 1.0}}, {"translation", {2, 0, 0}}});
  b.doc["scenes"][0]["nodes"].push_back(1);
  // Mesh 1 has its own TANGENT: kept as it is.
  std::vector<float> tan;
  for (std::size_t v = 0; v < pos.size() / 3; ++v) tan.insert(tan.end(), {1, 0, 0, -1});
  const int ft = b.floats(tan, "VEC4", 4);
  b.mesh_node({{"attributes", {{"POSITION", p}, {"NORMAL", n}, {"TEXCOORD_0", t}, {"TANGENT", ft}}}, {"indices", i}},
              {{"name", "FileTangents"}, {"translation", {0, 1, 0}}});
  // Mesh 2 has no NORMAL: glTF ignores TANGENT there, so none is written.
  b.mesh_node({{"attributes", {{"POSITION", p}, {"TEXCOORD_0", t}}}, {"indices", i}},
              {{"name", "NoNormals"}, {"translation", {0, 2, 0}}});
  const fs::path input = b.write(dir_ / "in");

  Scene baked;
  const fs::path out = cook_gltf(input, baked);
  ASSERT_EQ(baked.meshes.size(), 4u);
  EXPECT_FALSE(baked.meshes[0].primitives[0].generated_tangents.empty());
  EXPECT_EQ(baked.meshes[0].primitives[0].generated_tangents, baked.meshes[1].primitives[0].generated_tangents);
  EXPECT_TRUE(baked.meshes[2].primitives[0].generated_tangents.empty());
  EXPECT_TRUE(baked.meshes[3].primitives[0].generated_tangents.empty());
  EXPECT_FALSE(baked.meshes[3].primitives[0].tangents.empty()); // generated in world space

  const json in_doc = json::parse(read_bytes(input));
  const json doc = json::parse(read_bytes(out));
  const json& attrs = doc["meshes"][0]["primitives"][0]["attributes"];
  ASSERT_TRUE(attrs.contains("TANGENT"));
  const json& acc = doc["accessors"][attrs["TANGENT"].get<std::size_t>()];
  EXPECT_EQ(acc["type"], "VEC4");
  EXPECT_EQ(acc["componentType"], 5126);
  EXPECT_EQ(acc["count"], pos.size() / 3);
  EXPECT_EQ(doc["meshes"][1]["primitives"][0]["attributes"]["TANGENT"], ft);
  EXPECT_FALSE(doc["meshes"][2]["primitives"][0]["attributes"].contains("TANGENT"));
  ASSERT_EQ(doc["buffers"].size(), 2u);
  EXPECT_EQ(doc["buffers"][1]["uri"], "scene.tangents.bin");
  EXPECT_EQ(fs::file_size(dir_ / "out" / "scene.tangents.bin"), pos.size() / 3 * 16);
  EXPECT_EQ(read_bytes(dir_ / "out" / "scene.bin"), read_bytes(dir_ / "in" / "scene.bin"));

  // Apart from the extension and the tangents, the document is the input's.
  json stripped = doc;
  stripped.erase("extensionsUsed");
  for (json& mesh : stripped["meshes"]) mesh["primitives"][0].erase("extensions");
  stripped["meshes"][0]["primitives"][0]["attributes"].erase("TANGENT");
  stripped["accessors"].erase(stripped["accessors"].size() - 1);
  stripped["bufferViews"].erase(stripped["bufferViews"].size() - 1);
  stripped["buffers"].erase(1);
  EXPECT_EQ(stripped, in_doc);

  const Scene cooked = import_gltf(out);
  EXPECT_EQ(cooked.stats.generated_tangents, 1u); // only NoNormals, whose tangents glTF cannot carry
  expect_same_tangents(baked, cooked);
}

TEST_F(CookedTangents, GlbTangentsJoinTheBinaryChunk) {
  const fs::path sample = testing::samples_dir() / "BoxTextured" / "glTF-Binary" / "BoxTextured.glb";
  fs::create_directories(dir_ / "in");
  fs::copy_file(sample, dir_ / "in" / "BoxTextured.glb");
  Scene baked;
  const fs::path out = cook_gltf(dir_ / "in" / "BoxTextured.glb", baked);
  EXPECT_EQ(out.extension(), ".glb");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "out"), fs::directory_iterator()), 1); // no extra file
  const Scene cooked = import_gltf(out);
  EXPECT_EQ(baked.stats.generated_tangents, 1u);
  EXPECT_EQ(cooked.stats.generated_tangents, 0u);
  expect_same_tangents(baked, cooked);
}

TEST_F(CookedTangents, DracoPrimitivesGainAnUncompressedTangent) {
  // KHR_draco_mesh_compression: attributes outside the Draco stream are read as usual, in the
  // decoded vertex order.
  fs::copy(testing::samples_dir() / "Duck" / "glTF-Draco", dir_ / "in", fs::copy_options::recursive);
  Scene baked;
  const fs::path out = cook_gltf(dir_ / "in" / "Duck.gltf", baked);
  const json doc = json::parse(read_bytes(out));
  const json& prim = doc["meshes"][0]["primitives"][0];
  ASSERT_TRUE(prim["attributes"].contains("TANGENT"));
  EXPECT_FALSE(prim["extensions"]["KHR_draco_mesh_compression"]["attributes"].contains("TANGENT"));
  const Scene cooked = import_gltf(out);
  EXPECT_EQ(cooked.stats.draco_primitives, 1u);
  EXPECT_EQ(cooked.stats.generated_tangents, 0u);
  expect_same_tangents(baked, cooked);
}

TEST_F(CookedTangents, ATangentFileNameTheInputUsesIsNotReused) {
  GltfBuilder b;
  std::vector<float> pos, nrm, uv;
  std::vector<std::uint16_t> idx;
  add_grid(pos, nrm, uv, idx);
  const int p = b.floats(pos, "VEC3", 3), n = b.floats(nrm, "VEC3", 3), t = b.floats(uv, "VEC2", 2);
  const int i = b.accessor(b.view(idx), kUShort, idx.size(), "SCALAR");
  b.mesh_node({{"attributes", {{"POSITION", p}, {"NORMAL", n}, {"TEXCOORD_0", t}}}, {"indices", i}});
  const fs::path input = b.write(dir_ / "in", "scene.tangents"); // its buffer is scene.tangents.bin
  fs::rename(input, dir_ / "in" / "scene.gltf");
  Scene baked;
  const fs::path out = cook_gltf(dir_ / "in" / "scene.gltf", baked);
  const json doc = json::parse(read_bytes(out));
  ASSERT_EQ(doc["buffers"].size(), 2u);
  EXPECT_EQ(doc["buffers"][0]["uri"], "scene.tangents.bin");
  EXPECT_EQ(doc["buffers"][1]["uri"], "scene.2.tangents.bin");
  EXPECT_EQ(read_bytes(dir_ / "out" / "scene.tangents.bin"), read_bytes(dir_ / "in" / "scene.tangents.bin"));
  expect_same_tangents(baked, import_gltf(out));
}

} // namespace
} // namespace slf::cook
