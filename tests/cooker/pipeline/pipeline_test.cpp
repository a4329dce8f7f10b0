// SPDX-License-Identifier: Apache-2.0
// The stages together, on a shared sample: import -> place -> bake -> cluster/encode -> .slf
// write -> read -> decode. Each stage has its own tests; this one checks that their contracts
// fit (HRDF order, plane shapes, peak, placement metadata) and that what the reader gives back
// decodes to exactly what the encoder measured.
#include <filesystem>

#include <gtest/gtest.h>
#include <unistd.h>

#include "slf/cook/trace/embree_scene.h"
#include "slf/cook/trace/lights.h"
#include "slf/cook/encode/encode_object.h"
#include "slf/cook/import/gltf_import.h"
#include "slf/cook/measure/metrics.h"
#include "slf/cook/place/placement.h"
#include "slf/cook/bake/slf_bake.h"
#include "slf/cook/write/slf_writer.h"
#include "slf/decode/decode.h"
#include "slf/format/slf_reader.h"

namespace slf::cook {
namespace {

TEST(Pipeline, BoxTexturedCooksToAnAssetThatDecodesAsMeasured) {
  const std::filesystem::path gltf =
      std::filesystem::path(SLF_GLTF_SAMPLES) / "BoxTextured" / "glTF" / "BoxTextured.gltf";
  ASSERT_TRUE(std::filesystem::exists(gltf)) << gltf << ": the samples are part of the repository";

  const Scene scene = import_gltf(gltf);
  ASSERT_EQ(scene.meshes.size(), 1u);
  PlacementOptions placement;
  placement.resolution = 6;
  const std::vector<ObjectSamples> objects = place_samples(scene, placement);
  ASSERT_EQ(objects.size(), 1u);
  const ObjectSamples& box = objects[0];
  ASSERT_GT(box.points.size(), 8u);

  const EmbreeScene geometry(scene);
  const Lights lights(geometry);
  cook::BakeParams bake;
  bake.m1 = 8;
  bake.m2 = 8;
  bake.cell_strata = 1;
  bake.incident_samples = 16;
  bake.max_bounces = 2;
  const RawSlf raw = bake_slf(geometry, lights, box, bake);
  ASSERT_EQ(raw.n, box.points.size());
  ASSERT_EQ(raw.m1, 8);
  EXPECT_GT(raw.peak, 0.0f); // the default white sky has radiance 1
  for (float v : raw.plane(PlaneId::y).values) ASSERT_TRUE(std::isfinite(v));

  ObjectEncodeParams encode;
  encode.method = Method::ceob;
  encode.clusters = 2;
  for (auto& p : encode.planes) p.codec = {.k = 2, .t = 4};
  const EncodedObject encoded = encode_object(raw, encode);

  Placement where;
  where.kind = box.kind;
  where.width = static_cast<std::uint32_t>(box.width);
  where.height = static_cast<std::uint32_t>(box.height);
  where.uv_set = static_cast<std::uint32_t>(box.uv_set);
  SlfAsset asset;
  asset.objects.push_back(make_slf_object(box.name, encoded, encode, where,
                                          {.m1 = 8, .m2 = 8, .spp = 16, .seed = bake.seed, .peak = raw.peak}));
  const auto dir = std::filesystem::temp_directory_path() / ("slf_pipeline_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "box.slf";
  write_slf(path, asset);

  const Result<SlfAsset> loaded = load_asset(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  ASSERT_EQ(loaded.value().objects.size(), 1u);
  const SlfObject& object = loaded.value().objects[0];
  EXPECT_EQ(object.placement, where);
  for (int p = 0; p < 3; ++p) {
    const EncodedPlane& e = object.planes[p].encoded;
    ASSERT_EQ(validate(e), "");
    // Decoding the loaded plane reproduces the metrics measured at cook time exactly.
    const PlaneMetrics m = compare_planes(raw.planes[p], decode_plane(e), raw.peak);
    EXPECT_DOUBLE_EQ(m.sum_squared_error, encoded.metrics[p].sum_squared_error) << "plane " << p;
    EXPECT_DOUBLE_EQ(object.planes[p].metrics.psnr_eq5, encoded.metrics[p].psnr_eq5);
  }
  std::filesystem::remove_all(dir);
}

} // namespace
} // namespace slf::cook
