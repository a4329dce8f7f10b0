// SPDX-License-Identifier: Apache-2.0
// The bake stores each HRDF in the frame of its sample point's stored tangent, handedness
// included: on a near-mirror floor whose UVs make the generated tangent left-handed (w = -1,
// bitangent along +dP/dv), every HRDF peaks in the cell of the light's mirror direction in
// that frame, not in the right-handed frame_from_normal's (which mirrors the peak across the
// tangent). A runtime decoding in the stored frame (the cooked glTF's TANGENT) therefore puts
// highlights where a path tracer does (tests/runtime/gl/image_psnr_test.cpp measures that).
#include <gtest/gtest.h>

#include "cooker/import/gltf_test_util.h"
#include "slf/cook/bake/slf_bake.h"
#include "slf/cook/place/placement.h"
#include "slf/cook/trace/embree_scene.h"
#include "slf/cook/trace/lights.h"
#include "slf/math/concentric_map.h"
#include "slf/math/tangent_frame.h"

namespace slf::cook {
namespace {

using testing::GltfBuilder;
using testing::kUShort;
using nlohmann::json;

class SlfBakeFrame : public testing::TempDirTest {};

TEST_F(SlfBakeFrame, HrdfsPeakAtTheMirrorDirectionInTheStoredLeftHandedFrame) {
  GltfBuilder b;
  const int p = b.floats({-1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1}, "VEC3", 3);
  const int n = b.floats({0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0}, "VEC3", 3);
  const int uv = b.floats({0, 0, 1, 0, 1, 1, 0, 1}, "VEC2", 2); // u along +x, v along +z: w = -1
  const int idx = b.accessor(b.view(std::vector<std::uint16_t>{0, 2, 1, 0, 3, 2}), kUShort, 6, "SCALAR");
  b.mesh_node({{"attributes", {{"POSITION", p}, {"NORMAL", n}, {"TEXCOORD_0", uv}}}, {"indices", idx}, {"material", 0}});
  b.doc["materials"] = json::array({json{{"pbrMetallicRoughness", {{"metallicFactor", 1.0}, {"roughnessFactor", 0.05}}}}});
  b.doc["extensionsUsed"] = json::array({"KHR_lights_punctual"});
  b.doc["extensions"] = {{"KHR_lights_punctual", {{"lights", json::array({json{{"type", "point"}, {"intensity", 6.0}, {"extras", {{"radius", 0.1}}}}})}}}};
  const glm::vec3 light(0.4f, 1.3f, 0.3f);
  b.doc["nodes"].push_back({{"translation", {light.x, light.y, light.z}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  b.doc["scenes"][0]["nodes"].push_back(1);
  const Scene scene = import_gltf(b.write(dir_));
  const EmbreeScene geometry(scene);
  const Lights lights(geometry);
  PlacementOptions placement;
  placement.resolution = 4;
  const std::vector<ObjectSamples> samples = place_samples(scene, placement);
  BakeParams params;
  params.m1 = 32;
  params.m2 = 16;
  params.cell_strata = 1;
  params.incident_samples = 64;
  params.max_bounces = 1;
  params.threads = 2;
  const RawSlf raw = bake_slf(geometry, lights, samples[0], params);

  const auto cell = [&](glm::vec3 local) {
    const glm::vec2 s = hemisphere_to_square(local);
    return glm::ivec2(std::min(static_cast<int>(s.x * params.m1), params.m1 - 1), std::min(static_cast<int>(s.y * params.m2), params.m2 - 1));
  };
  int checked = 0;
  for (std::size_t i = 0; i < samples[0].points.size(); ++i) {
    const SamplePoint& pt = samples[0].points[i];
    const SurfaceHit hit = geometry.point(0, pt.primitive, pt.triangle, pt.barycentric);
    ASSERT_TRUE(hit.has_tangent);
    ASSERT_LT(hit.tangent.w, 0.0f);
    const glm::vec3 wi = glm::normalize(light - hit.position);
    const glm::vec3 mirror = 2.0f * glm::dot(hit.normal, wi) * hit.normal - wi;
    const std::span<const float> y = raw.plane(PlaneId::y).hrdf(i);
    const auto peak = static_cast<int>(std::max_element(y.begin(), y.end()) - y.begin());
    const glm::ivec2 got(peak / params.m2, peak % params.m2);
    const glm::ivec2 stored = cell(hit.frame().to_local(mirror));
    const glm::ivec2 right_handed = cell(frame_from_normal(hit.normal).to_local(mirror));
    EXPECT_LE(glm::abs(got - stored).x + glm::abs(got - stored).y, 2) << "HRDF " << i;
    if (glm::abs(stored - right_handed).x + glm::abs(stored - right_handed).y > 4) {
      EXPECT_GT(glm::abs(got - right_handed).x + glm::abs(got - right_handed).y, 2) << "HRDF " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 4); // the two frames disagree on most of the floor
}

} // namespace
} // namespace slf::cook
