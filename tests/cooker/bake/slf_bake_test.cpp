// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/bake/slf_bake.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "cooker/trace/bake_test_scenes.h"
#include "slf/cook/trace/path_tracer.h"

namespace slf::cook {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// A scene with its Embree geometry and lights (the scene must outlive both).
struct Rig {
  explicit Rig(Scene s) : scene(std::move(s)), geometry(scene), lights(geometry) {}
  Scene scene;
  EmbreeScene geometry;
  Lights lights;

  RawSlf bake(const ObjectSamples& samples, const BakeParams& params, const Progress& progress = {}) const {
    return bake_slf(geometry, lights, samples, params, progress);
  }
};

// A 6 x 6 floor in z = 0 facing +z (mesh 0) with material 0.
Scene floor_scene(const Material& material) {
  Scene s;
  s.materials.push_back(material);
  test::add_mesh(s, test::make_quad({-3, -3, 0}, {6, 0, 0}, {0, 6, 0}, 0), "floor");
  return s;
}

void add_sphere_light(Scene& s, glm::vec3 position, float intensity, float radius) {
  PunctualLight l;
  l.name = "sphere";
  l.type = LightType::point;
  l.position = position;
  l.intensity = intensity;
  l.radius = radius;
  s.lights.push_back(l);
}

// `count` points of the floor's first triangle near the centre of the quad (x = -3 + 6(u + v),
// y = -3 + 6v), all within 0.3 of it.
ObjectSamples floor_points(int count) {
  ObjectSamples o;
  o.name = "floor";
  o.mesh = 0;
  o.kind = PlacementKind::vertex;
  for (int i = 0; i < count; ++i)
    o.points.push_back({0, 0, glm::vec2(0.01f + 0.005f * static_cast<float>(i % 4), 0.48f + 0.01f * static_cast<float>(i / 4))});
  return o;
}

Material glossy_material(float alpha) {
  Material m;
  m.name = "glossy";
  m.base_color_factor = glm::vec4(0.9f, 0.8f, 0.6f, 1.0f);
  m.metallic_factor = 1.0f;
  m.roughness_factor = std::sqrt(alpha);
  return m;
}

BakeParams small_params(BakeMode mode) {
  BakeParams p;
  p.m1 = 8;
  p.m2 = 4;
  p.mode = mode;
  p.cell_strata = 1;
  p.incident_samples = 64;
  p.direction_paths = 4;
  return p;
}

double mean_y(const RawSlf& slf, std::size_t i) {
  double sum = 0.0;
  for (float v : slf.plane(PlaneId::y).hrdf(i)) sum += v;
  return sum / static_cast<double>(slf.plane(PlaneId::y).hrdf_size());
}

TEST(SlfBakeLambert, ConstantSkyIsRhoInEveryCell) {
  // Under a constant sky of radiance L the irradiance of an open plane is pi L, so a Lambert
  // surface of albedo rho has L_o = rho L in every outgoing direction. Cosine, environment and
  // Lambert densities are all the same here, so both estimators are exact up to rounding.
  Scene s = floor_scene(test::lambert_material(glm::vec3(0.25f, 0.5f, 0.75f)));
  s.environment.kind = Environment::Kind::constant;
  s.environment.color = glm::vec3(2.0f);
  const Rig rig(std::move(s));
  const ObjectSamples pts = floor_points(3);
  for (BakeMode mode : {BakeMode::shared_incident, BakeMode::per_direction}) {
    const RawSlf slf = rig.bake(pts, small_params(mode));
    ASSERT_EQ(slf.n, 3u);
    EXPECT_EQ(slf.name, "floor");
    EXPECT_FLOAT_EQ(slf.peak, 2.0f);
    for (std::size_t i = 0; i < slf.n; ++i)
      for (int a = 0; a < slf.m1; ++a)
        for (int b = 0; b < slf.m2; ++b) {
          const glm::vec3 rgb = slf.rgb(i, a, b);
          EXPECT_NEAR(rgb.x, 0.5f, 1e-3f) << "cell " << a << "," << b;
          EXPECT_NEAR(rgb.y, 1.0f, 1e-3f);
          EXPECT_NEAR(rgb.z, 1.5f, 1e-3f);
        }
  }
}

TEST(SlfBakeLambert, SphereLightMatchesAnalyticDirectLighting) {
  // A spherical light of intensity I wholly above the plane gives E = I cos(theta) / d^2
  // exactly (pi L sin^2 of the half angle times cos theta, L = I / (pi r^2)), so
  // L_o = rho / pi * I cos(theta) / d^2 in every direction.
  const float rho = 0.5f, intensity = 3.0f, h = 1.0f;
  Scene s = floor_scene(test::lambert_material(glm::vec3(rho)));
  const glm::vec3 light(0.06f, 0.0f, h);
  add_sphere_light(s, light, intensity, 0.1f);
  const Rig rig(std::move(s));
  const ObjectSamples pts = floor_points(2);
  for (BakeMode mode : {BakeMode::shared_incident, BakeMode::per_direction}) {
    const RawSlf slf = rig.bake(pts, small_params(mode));
    EXPECT_FLOAT_EQ(slf.peak, intensity / (kPi * 0.01f));
    for (std::size_t i = 0; i < slf.n; ++i) {
      const SamplePoint& sp = pts.points[i];
      const glm::vec3 to_light = light - rig.geometry.point(0, sp.primitive, sp.triangle, sp.barycentric).position;
      const float d2 = glm::dot(to_light, to_light);
      const double want = rho / kPi * intensity * (to_light.z / std::sqrt(d2)) / d2;
      EXPECT_NEAR(mean_y(slf, i), want, 0.03 * want) << "point " << i;
      for (float v : slf.plane(PlaneId::y).hrdf(i)) EXPECT_NEAR(v, want, 0.15 * want);
    }
  }
}

TEST(SlfBakeGlossy, SharedIncidentAgreesWithPerDirection) {
  // GGX alpha 0.2 under a spherical light off to the side, so that the highlight crosses some
  // cells: the two unbiased estimators agree cell by cell within their noise.
  Scene s = floor_scene(glossy_material(0.2f));
  add_sphere_light(s, {0.8f, 0.0f, 1.0f}, 2.0f, 0.15f);
  s.environment.kind = Environment::Kind::constant;
  s.environment.color = glm::vec3(0.05f);
  const Rig rig(std::move(s));
  const ObjectSamples pts = floor_points(1);
  BakeParams shared = small_params(BakeMode::shared_incident);
  shared.cell_strata = 8;
  shared.incident_samples = 512;
  shared.guided_samples = 4;
  BakeParams direct = small_params(BakeMode::per_direction);
  direct.cell_strata = 8;
  direct.direction_paths = 64;
  const RawSlf a = rig.bake(pts, shared), b = rig.bake(pts, direct);
  double diff2 = 0.0, ref2 = 0.0, peak = 0.0;
  const auto ya = a.plane(PlaneId::y).hrdf(0), yb = b.plane(PlaneId::y).hrdf(0);
  for (std::size_t c = 0; c < ya.size(); ++c) {
    diff2 += (ya[c] - yb[c]) * (ya[c] - yb[c]);
    ref2 += yb[c] * yb[c];
    peak = std::max(peak, static_cast<double>(yb[c]));
  }
  EXPECT_GT(peak, 4.0 * mean_y(b, 0)) << "the highlight must be in the HRDF for this test to mean anything";
  EXPECT_LT(std::sqrt(diff2 / ref2), 0.1);
  EXPECT_NEAR(mean_y(a, 0), mean_y(b, 0), 0.03 * mean_y(b, 0));
}

TEST(SlfBakeGlossy, ModesAgreeInExpectation) {
  // Unbiasedness of the pooled estimator, material by material: shared_incident averaged over
  // 8 seeds against per_direction with many paths, on a floor with a Lambert wall (indirect
  // light), a spherical light and a dim sky. The tolerances are the noise of both sides
  // (per_direction's sum over cells moved by 3% between 256 and 1024 paths; at alpha 0.05 by
  // 11% between 64 and 2048, where shared_incident stayed within 0.5% from N 256 to 4096, so
  // that case is left to the speedup measurement). Metallic GGX (alpha 0.1, Schlick), a gold
  // conductor (alpha 0.1: the float real-arithmetic Fresnel of the inner loop) and a glTF
  // dielectric (coupled diffuse + GGX, alpha 0.3: the separable diffuse sums).
  Material gold = glossy_material(0.1f);
  gold.conductor = Conductor{"custom", glm::vec3(0.143f, 0.374f, 1.442f), glm::vec3(3.983f, 2.385f, 1.603f)};
  Material dielectric = glossy_material(0.3f);
  dielectric.metallic_factor = 0.0f;
  for (const Material& m : {glossy_material(0.1f), gold, dielectric}) {
    Scene s = floor_scene(m);
    s.materials.push_back(test::lambert_material(glm::vec3(0.7f, 0.5f, 0.3f)));
    test::add_mesh(s, test::make_quad({-3, 1, 0}, {6, 0, 0}, {0, 0, 3}, 1), "wall"); // y = 1, facing -y
    add_sphere_light(s, {0.6f, -0.4f, 1.2f}, 2.0f, 0.15f);
    s.environment.kind = Environment::Kind::constant;
    s.environment.color = glm::vec3(0.05f);
    const Rig rig(std::move(s));
    const ObjectSamples pts = floor_points(1);
    BakeParams direct = small_params(BakeMode::per_direction);
    direct.cell_strata = 4;
    direct.direction_paths = 256;
    const RawSlf b = rig.bake(pts, direct);
    const auto yb = b.plane(PlaneId::y).hrdf(0);
    std::vector<double> ya(yb.size(), 0.0);
    const int seeds = 8;
    for (int seed = 0; seed < seeds; ++seed) {
      BakeParams shared = small_params(BakeMode::shared_incident);
      shared.cell_strata = 4;
      shared.incident_samples = 256;
      shared.guided_samples = 4;
      shared.seed = 100 + static_cast<std::uint64_t>(seed);
      const RawSlf a = rig.bake(pts, shared);
      const auto y = a.plane(PlaneId::y).hrdf(0);
      for (std::size_t c = 0; c < y.size(); ++c) ya[c] += y[c] / seeds;
    }
    double diff2 = 0.0, ref2 = 0.0, sa = 0.0, sb = 0.0;
    for (std::size_t c = 0; c < yb.size(); ++c) {
      diff2 += (ya[c] - yb[c]) * (ya[c] - yb[c]);
      ref2 += static_cast<double>(yb[c]) * yb[c];
      sa += ya[c];
      sb += yb[c];
    }
    EXPECT_LT(std::sqrt(diff2 / ref2), 0.12) << m.name << (m.conductor ? " (conductor)" : "");
    EXPECT_NEAR(sa, sb, 0.04 * sb) << m.name << (m.conductor ? " (conductor)" : "");
  }
}

TEST(SlfBakeMirror, DeltaLobeComesFromGuidedSamples) {
  // A perfect mirror (F0 = 0.5, Schlick) under a constant sky of radiance L reflects the sky in
  // every direction: L_o = F(cos theta_o) L, between F0 L and L. Only the guided samples can
  // find a delta lobe, so shared_incident must still get it right, and match per_direction.
  Material m;
  m.name = "mirror";
  m.base_color_factor = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  m.metallic_factor = 1.0f;
  m.roughness_factor = 0.0f;
  m.perfect_specular = true;
  Scene s = floor_scene(m);
  s.environment.kind = Environment::Kind::constant;
  s.environment.color = glm::vec3(1.0f);
  const Rig rig(std::move(s));
  const ObjectSamples pts = floor_points(1);
  BakeParams p = small_params(BakeMode::shared_incident);
  // The two modes jitter their strata differently, and F changes fast in the grazing cells:
  // 8 x 8 strata keep that difference well under the 5% tolerance (4 x 4 left one cell at 5.2%).
  p.cell_strata = 8;
  const RawSlf a = rig.bake(pts, p);
  p.mode = BakeMode::per_direction;
  p.direction_paths = 1;
  const RawSlf b = rig.bake(pts, p);
  const auto ya = a.plane(PlaneId::y).hrdf(0), yb = b.plane(PlaneId::y).hrdf(0);
  for (std::size_t c = 0; c < ya.size(); ++c) {
    EXPECT_GE(ya[c], 0.5f * 0.999f) << "cell " << c;
    EXPECT_LE(ya[c], 1.0f) << "cell " << c;
    EXPECT_NEAR(ya[c], yb[c], 0.05f * yb[c]) << "cell " << c;
  }
}

TEST(SlfBakeDeterminism, ThreadCountDoesNotMatterSeedDoes) {
  Scene s = floor_scene(glossy_material(0.2f));
  add_sphere_light(s, {0.5f, 0.0f, 1.0f}, 2.0f, 0.15f);
  const Rig rig(std::move(s));
  const ObjectSamples pts = floor_points(8);
  for (BakeMode mode : {BakeMode::shared_incident, BakeMode::per_direction}) {
    BakeParams p = small_params(mode);
    p.incident_samples = 16;
    p.direction_paths = 1;
    p.threads = 1;
    const RawSlf one = rig.bake(pts, p);
    p.threads = 2;
    const RawSlf two = rig.bake(pts, p);
    p.seed = 2;
    const RawSlf other = rig.bake(pts, p);
    for (int plane = 0; plane < 3; ++plane) {
      const auto& v1 = one.planes[static_cast<std::size_t>(plane)].values;
      const auto& v2 = two.planes[static_cast<std::size_t>(plane)].values;
      const auto& v3 = other.planes[static_cast<std::size_t>(plane)].values;
      ASSERT_EQ(v1.size(), v2.size());
      EXPECT_EQ(std::memcmp(v1.data(), v2.data(), v1.size() * sizeof(float)), 0) << "plane " << plane;
      EXPECT_NE(std::memcmp(v1.data(), v3.data(), v1.size() * sizeof(float)), 0) << "plane " << plane;
    }
  }
}

TEST(SlfBakeProgress, ReachesTotalAndCancels) {
  Scene s = floor_scene(test::lambert_material(glm::vec3(0.5f)));
  s.environment.kind = Environment::Kind::constant;
  s.environment.color = glm::vec3(1.0f);
  const Rig rig(std::move(s));
  const ObjectSamples pts = floor_points(12);
  BakeParams p = small_params(BakeMode::shared_incident);
  p.incident_samples = 8;
  p.threads = 2;

  std::vector<ProgressInfo> calls;
  rig.bake(pts, p, [&](const ProgressInfo& info) {
    calls.push_back(info); // serialised by bake_slf
    return true;
  });
  ASSERT_FALSE(calls.empty());
  for (std::size_t i = 1; i < calls.size(); ++i) EXPECT_GE(calls[i].done, calls[i - 1].done);
  EXPECT_EQ(calls.back().done, 12u);
  EXPECT_EQ(calls.back().total, 12u);
  EXPECT_EQ(calls.back().stage, "bake");

  p.threads = 1;
  try {
    rig.bake(pts, p, [](const ProgressInfo& info) { return info.done < 3; });
    FAIL() << "no Cancelled";
  } catch (const Cancelled& e) {
    EXPECT_EQ(e.stage(), "bake");
    EXPECT_EQ(e.done(), 3u);
    EXPECT_EQ(e.total(), 12u);
  }
}

TEST(SlfBakeYcbcr, GreySceneHasNoChroma) {
  Scene s = floor_scene(glossy_material(0.3f));
  s.materials[0].base_color_factor = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
  add_sphere_light(s, {0.5f, 0.0f, 1.0f}, 2.0f, 0.15f);
  const Rig rig(std::move(s));
  const RawSlf slf = rig.bake(floor_points(2), small_params(BakeMode::shared_incident));
  for (std::size_t c = 0; c < slf.plane(PlaneId::y).values.size(); ++c) {
    const float y = slf.plane(PlaneId::y).values[c];
    EXPECT_GT(y, 0.0f);
    EXPECT_NEAR(slf.plane(PlaneId::cb).values[c], 0.0f, 1e-6f * y);
    EXPECT_NEAR(slf.plane(PlaneId::cr).values[c], 0.0f, 1e-6f * y);
  }
}

TEST(SlfBakeParams, RejectsBadInput) {
  Scene s = floor_scene(test::lambert_material(glm::vec3(0.5f)));
  add_sphere_light(s, {0, 0, 1}, 1.0f, 0.1f);
  const Rig rig(std::move(s));
  BakeParams p = small_params(BakeMode::shared_incident);
  p.m1 = 0;
  EXPECT_THROW(rig.bake(floor_points(1), p), std::invalid_argument);
  p = small_params(BakeMode::shared_incident);
  p.light_fraction = 1.5f;
  EXPECT_THROW(rig.bake(floor_points(1), p), std::invalid_argument);
  p.light_fraction = 1.0f;
  p.guided_samples = 0;
  EXPECT_THROW(rig.bake(floor_points(1), p), std::invalid_argument);
  ObjectSamples bad = floor_points(1);
  bad.points[0].triangle = 2; // the quad has two
  EXPECT_THROW(rig.bake(bad, small_params(BakeMode::shared_incident)), std::invalid_argument);
  bad = floor_points(1);
  bad.mesh = 3;
  EXPECT_THROW(rig.bake(bad, small_params(BakeMode::shared_incident)), std::invalid_argument);
}

TEST(SlfBakePeak, DeltaLightsOnlyFallBackToTheBrightestValue) {
  Scene s = floor_scene(test::lambert_material(glm::vec3(0.5f)));
  add_sphere_light(s, {0, 0, 1}, 1.0f, 0.0f); // a point light: no radiance
  const Rig rig(std::move(s));
  EXPECT_EQ(light_peak_luminance(rig.scene), 0.0f);
  const RawSlf slf = rig.bake(floor_points(1), small_params(BakeMode::shared_incident));
  const auto& y = slf.plane(PlaneId::y).values;
  EXPECT_EQ(slf.peak, *std::max_element(y.begin(), y.end()));
}

} // namespace
} // namespace slf::cook
