// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/trace/path_tracer.h"

#include <cmath>
#include <cstring>
#include <numbers>
#include <optional>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "bake_test_scenes.h"

namespace slf::cook {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// Everything a test needs to trace a hand-made scene.
struct Tracer {
  explicit Tracer(const Scene& s, PathTracerSettings settings = {})
      : geometry(s), lights(geometry), tracer(geometry, lights, settings) {}
  EmbreeScene geometry;
  Lights lights;
  PathTracer tracer;

  // The floor point below (x, y) (the floor is the first mesh, in z = 0, facing +z).
  SurfaceHit floor_point(float x, float y) const {
    Ray up;
    up.origin = {x, y, -1.0f};
    up.direction = {0, 0, 1};
    const auto hit = geometry.intersect(up);
    EXPECT_TRUE(hit);
    EXPECT_EQ(hit->mesh, 0);
    return *hit;
  }
};

// Mean and standard error of n samples of f().
template <class F> std::pair<Spectrum, Spectrum> mean_and_error(int n, F f) {
  glm::dvec3 sum(0.0), sum2(0.0);
  for (int i = 0; i < n; ++i) {
    const glm::dvec3 v(f(i));
    sum += v;
    sum2 += v * v;
  }
  const glm::dvec3 mean = sum / static_cast<double>(n);
  const glm::dvec3 var = glm::max(sum2 / static_cast<double>(n) - mean * mean, glm::dvec3(0.0));
  return {Spectrum(mean), Spectrum(glm::sqrt(var / static_cast<double>(n)))};
}

Scene floor_scene(float rho) {
  Scene s;
  s.materials.push_back(test::lambert_material(glm::vec3(rho)));
  test::add_mesh(s, test::make_quad({-3, -3, 0}, {6, 0, 0}, {0, 6, 0}, 0), "floor");
  return s;
}

Spectrum trace_outgoing(const Tracer& t, const SurfaceHit& hit, glm::vec3 w_o, int samples, std::uint64_t seed) {
  Rng rng(seed);
  return t.tracer.outgoing_radiance(hit, w_o, rng, samples);
}

void expect_relative(Spectrum got, Spectrum want, float tol, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tol * want[c]) << what << " channel " << c;
}

TEST(BakeFurnace, ClosedEmittingLambertBox) {
  // Inside a closed enclosure whose walls emit L_e and reflect rho (Lambert), L = L_e + rho L
  // everywhere, so L = L_e / (1 - rho) whatever the shape (Kajiya 1986's equation with a
  // constant solution): emission, next-event estimation of the area lights, MIS, Russian
  // roulette and the bounce limit all have to be right for it to come out.
  // An emitting, reflecting box inside (facing outwards) adds occlusion and convex geometry
  // without changing the solution.
  for (float rho : {0.5f, 0.8f}) {
    Scene s;
    s.materials.push_back(test::lambert_material(glm::vec3(rho), glm::vec3(1.0f, 0.5f, 2.0f)));
    test::add_mesh(s, test::make_inward_box({-1, -1, -1}, {1, 1, 1}, 0), "box");
    test::add_mesh(s, test::flipped(test::make_inward_box({-0.3f, -0.3f, -0.3f}, {0.3f, 0.3f, 0.3f}, 0)), "block");
    const Tracer t(s, {200, 3});
    const Spectrum want = glm::vec3(1.0f, 0.5f, 2.0f) / (1.0f - rho);
    Rng rng(derive_seed(1, static_cast<std::uint64_t>(rho * 10)));
    const int n = 6000;
    const auto [mean, err] = mean_and_error(n, [&](int) {
      Ray r;
      r.origin = {0.6f, -0.5f, 0.5f};
      const float z = static_cast<float>(2.0 * rng.uniform() - 1.0), phi = static_cast<float>(2.0 * kPi * rng.uniform());
      const float sxy = std::sqrt(1.0f - z * z);
      r.direction = {sxy * std::cos(phi), sxy * std::sin(phi), z};
      return t.tracer.radiance(r, rng);
    });
    for (int c = 0; c < 3; ++c) {
      EXPECT_LT(err[c], 0.01f * want[c]) << "rho " << rho; // the estimate is precise enough to mean something
      EXPECT_NEAR(mean[c], want[c], 4.0f * err[c] + 0.003f * want[c]) << "rho " << rho << " channel " << c;
    }
    // outgoing_radiance at a wall point sees the same equilibrium.
    const SurfaceHit wall = t.geometry.point(0, 0, 0, {0.3f, 0.3f});
    const Spectrum lo = trace_outgoing(t, wall, glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f)), 6000, 5);
    expect_relative(lo, want, 0.04f, "outgoing_radiance");
  }
}

TEST(BakeDirect, SphereLightOnLambertPlane) {
  // A sphere of radius r and radiance L_e fully above the horizon gives the irradiance
  // E = pi L_e (r/d)^2 cos(theta) = I cos(theta) / d^2 (it acts as a point of intensity
  // I = pi r^2 L_e); L_o = rho / pi E. The small sphere is found by light sampling; the
  // large one (30 degrees wide from the nearest point) also by BSDF sampling, so its MIS
  // weights matter.
  const float rho = 0.5f, intensity = 2.0f;
  for (float radius : {0.1f, 0.5f}) {
    Scene s = floor_scene(rho);
    PunctualLight light;
    light.name = "bulb";
    light.position = {0, 0, 1};
    light.radius = radius;
    light.intensity = intensity;
    light.color = {1.0f, 0.8f, 0.6f};
    s.lights.push_back(light);
    const Tracer t(s);
    for (glm::vec2 q : {glm::vec2(0.0f), glm::vec2(0.5f, 0.1f), glm::vec2(1.0f, -0.3f)}) {
      const glm::vec3 to = light.position - glm::vec3(q, 0.0f);
      const float d2 = glm::dot(to, to), cos_t = to.z / std::sqrt(d2);
      const Spectrum want = light.color * (rho / kPi * intensity * cos_t / d2);
      expect_relative(trace_outgoing(t, t.floor_point(q.x, q.y), {0, 0, 1}, 4000, 3), want, 0.015f, "sphere light");
    }
  }
}

TEST(BakeDirect, SphereLightShadowsAnotherLight) {
  // Sphere light B (r = 0.5 at height 2) sits between sphere light A (r = 0.1 at height 4,
  // 50x brighter) and the floor. From the origin A's cone (half-angle asin 0.025) lies inside
  // B's (asin 0.25): A is hidden, L_o = rho/pi I_B / 2^2. From (2.5, 0) both are fully visible
  // (the segment to A passes 1.06 from B's centre): L_o = rho/pi sum I cos / d^2. Breaking
  // either the shadow test against spheres (A leaks through B: 13.5x too bright at the
  // origin) or the MIS weight of BSDF rays that stop at B fails this.
  const float rho = 0.5f;
  Scene s = floor_scene(rho);
  const auto add = [&](const char* name, glm::vec3 p, float r, float intensity) {
    PunctualLight l;
    l.name = name;
    l.position = p;
    l.radius = r;
    l.intensity = intensity;
    s.lights.push_back(l);
  };
  add("A", {0, 0, 4}, 0.1f, 50.0f);
  add("B", {0, 0, 2}, 0.5f, 1.0f);
  const Tracer t(s);
  const Spectrum below(rho / kPi * 1.0f / 4.0f);
  // A draws 50/51 of the light samples, so B is found mostly by BSDF sampling: many paths.
  expect_relative(trace_outgoing(t, t.floor_point(0.0f, 0.0f), {0, 0, 1}, 100000, 3), below, 0.04f, "A hidden by B");
  Spectrum side(0.0f);
  for (const PunctualLight& l : s.lights) {
    const glm::vec3 to = l.position - glm::vec3(2.5f, 0.0f, 0.0f);
    const float d2 = glm::dot(to, to);
    side += Spectrum(rho / kPi * l.intensity * (to.z / std::sqrt(d2)) / d2);
  }
  expect_relative(trace_outgoing(t, t.floor_point(2.5f, 0.0f), {0, 0, 1}, 20000, 4), side, 0.03f, "both visible");
}

TEST(BakeDirect, PointSpotAndDirectionalLights) {
  const float rho = 0.6f;
  Scene s = floor_scene(rho);
  PunctualLight point;
  point.name = "point";
  point.position = {0.2f, -0.1f, 1.5f};
  point.intensity = 3.0f;
  point.color = {1.0f, 0.5f, 0.25f};
  s.lights = {point};
  {
    const Tracer t(s);
    for (glm::vec2 q : {glm::vec2(0.0f), glm::vec2(1.0f, 0.5f)}) {
      const glm::vec3 to = point.position - glm::vec3(q, 0.0f);
      const float d2 = glm::dot(to, to), cos_t = to.z / std::sqrt(d2);
      const Spectrum want = point.color * (rho / kPi * point.intensity * cos_t / d2);
      expect_relative(trace_outgoing(t, t.floor_point(q.x, q.y), glm::normalize(glm::vec3(0.3f, 0, 1)), 4, 1),
                      want, 1e-4f, "point light");
    }
  }
  PunctualLight spot = point;
  spot.type = LightType::spot;
  spot.position = {0, 0, 1};
  spot.direction = {0, 0, -1};
  spot.inner_cone_angle = 0.2f;
  spot.outer_cone_angle = 0.4f;
  s.lights = {spot};
  {
    const Tracer t(s);
    const auto at_angle = [&](float angle) {
      const float x = std::tan(angle);
      return trace_outgoing(t, t.floor_point(x, 0.0f), {0, 0, 1}, 4, 1);
    };
    const auto unshadowed = [&](float angle) {
      const float cos_t = std::cos(angle), d2 = 1.0f / (cos_t * cos_t);
      return spot.color * (rho / kPi * spot.intensity * cos_t / d2);
    };
    expect_relative(at_angle(0.1f), unshadowed(0.1f), 1e-4f, "inside the inner cone");
    const float ramp = (std::cos(0.3f) - std::cos(0.4f)) / (std::cos(0.2f) - std::cos(0.4f));
    expect_relative(at_angle(0.3f), unshadowed(0.3f) * (ramp * ramp), 1e-3f, "between the cones");
    EXPECT_EQ(at_angle(0.5f), Spectrum(0.0f));
  }
  PunctualLight sun;
  sun.name = "sun";
  sun.type = LightType::directional;
  sun.direction = glm::normalize(glm::vec3(0.3f, 0.0f, -1.0f));
  sun.intensity = 2.0f;
  s.lights = {sun};
  {
    const Tracer t(s);
    const Spectrum want = Spectrum(rho / kPi * sun.intensity * -sun.direction.z);
    expect_relative(trace_outgoing(t, t.floor_point(0.4f, 0.4f), {0, 0, 1}, 4, 1), want, 1e-4f, "directional");
  }
}

// Irradiance from a parallel Lambertian rectangle a x b of radiance L at height c above a
// corner: pi L times the form factor (Howell's catalogue, configuration B-3).
double corner_irradiance(double a, double b, double c, double radiance) {
  const double x = a / c, y = b / c;
  const double f = (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
                    y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
                   (2.0 * std::numbers::pi);
  return std::numbers::pi * radiance * f;
}

TEST(BakeDirect, AreaLightQuadOnLambertPlane) {
  const float rho = 0.5f;
  Scene s = floor_scene(rho);
  Material emitter = test::lambert_material(glm::vec3(0.0f), glm::vec3(4.0f, 2.0f, 1.0f));
  s.materials.push_back(emitter);
  // A 1 x 0.6 rectangle at height 0.8, centred above the origin, facing down.
  test::add_mesh(s, test::make_quad({-0.5f, -0.3f, 0.8f}, {0, 0.6f, 0}, {1.0f, 0, 0}, 1), "panel");
  const Tracer t(s);
  const double e = 4.0 * corner_irradiance(0.5, 0.3, 0.8, 1.0);
  const Spectrum want = emitter.emissive_factor * static_cast<float>(rho / std::numbers::pi * e);
  expect_relative(trace_outgoing(t, t.floor_point(0.0f, 0.0f), {0, 0, 1}, 4000, 9), want, 0.02f, "under the centre");
  // Under a corner of the panel.
  const double e_corner = corner_irradiance(1.0, 0.6, 0.8, 1.0);
  expect_relative(trace_outgoing(t, t.floor_point(-0.5f, -0.3f), {0, 0, 1}, 4000, 10),
                  emitter.emissive_factor * static_cast<float>(rho / std::numbers::pi * e_corner), 0.03f,
                  "under a corner");
}

TEST(BakeDirect, SeveralLightsAddUp) {
  // A point light, a spherical light and an area light together: light selection by power
  // must weigh each sample by its selection probability for the sum to come out.
  const float rho = 0.5f;
  Scene s = floor_scene(rho);
  s.materials.push_back(test::lambert_material(glm::vec3(0.0f), glm::vec3(4.0f, 2.0f, 1.0f)));
  test::add_mesh(s, test::make_quad({-0.5f, -0.3f, 0.8f}, {0, 0.6f, 0}, {1.0f, 0, 0}, 1), "panel");
  PunctualLight point;
  point.position = {2.0f, 0.0f, 1.0f};
  point.intensity = 0.5f;
  PunctualLight bulb;
  bulb.position = {-2.0f, 0.0f, 1.5f};
  bulb.radius = 0.3f;
  bulb.intensity = 20.0f;
  bulb.color = {0.2f, 0.4f, 1.0f};
  s.lights = {point, bulb};
  const Tracer t(s);
  const auto punctual = [&](const PunctualLight& l) {
    const float d2 = glm::dot(l.position, l.position), cos_t = l.position.z / std::sqrt(d2);
    return l.color * (rho / kPi * l.intensity * cos_t / d2);
  };
  const Spectrum want = punctual(point) + punctual(bulb) +
                        glm::vec3(4.0f, 2.0f, 1.0f) *
                            static_cast<float>(rho / std::numbers::pi * 4.0 * corner_irradiance(0.5, 0.3, 0.8, 1.0));
  const SurfaceHit hit = t.floor_point(0.0f, 0.0f);
  Rng rng(12);
  const auto [mean, err] = mean_and_error(40000, [&](int) { return t.tracer.outgoing_radiance(hit, {0, 0, 1}, rng, 1); });
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(err[c], 0.01f * want[c]);
    EXPECT_NEAR(mean[c], want[c], 4.0f * err[c] + 1e-3f * want[c]) << "channel " << c;
  }
}

TEST(BakeDirect, ConstantEnvironmentOnLambertPlane) {
  const float rho = 0.7f;
  Scene s = floor_scene(rho);
  s.environment.kind = Environment::Kind::constant;
  s.environment.color = {0.7f, 0.8f, 0.9f};
  const Tracer t(s);
  expect_relative(trace_outgoing(t, t.floor_point(0.3f, 0.1f), glm::normalize(glm::vec3(1, 0, 1)), 500, 2),
                  s.environment.color * rho, 1e-3f, "constant sky");
}

TEST(BakeDirect, LatLongEnvironmentOnLambertPlane) {
  // A 16 x 8 image: the lower half (below the horizon, v >= 0.5) bright, the upper half dim
  // but for one very bright texel. Importance sampling draws mostly below the horizon, which
  // an upward-facing plane cannot see, and carries the bright texel almost alone, so only a
  // correct density gives L_o = rho / pi * sum over upper texels of L * integral of cos over
  // the texel, = rho / W * sum of L (sin^2 theta_1 - sin^2 theta_0).
  const float rho = 0.5f;
  const int w = 16, h = 8;
  Scene s = floor_scene(rho);
  // The floor lies in z = 0 facing +z; the lat-long image is +Y up, so turn the floor.
  for (glm::vec3& p : s.meshes[0].primitives[0].positions) p = {p.x, p.z, -p.y};
  for (glm::vec3& n : s.meshes[0].primitives[0].normals) n = {0, 1, 0};
  s.environment.kind = Environment::Kind::lat_long;
  s.environment.color = glm::vec3(1.0f, 0.5f, 2.0f);
  s.environment.width = w;
  s.environment.height = h;
  glm::dvec3 want(0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec3 c = y >= h / 2 ? glm::vec3(5.0f) : (y == 1 && x == 5) ? glm::vec3(300.0f, 200.0f, 100.0f)
                                                                            : glm::vec3(0.5f, 1.0f, 1.5f);
      s.environment.rgb.insert(s.environment.rgb.end(), {c.x, c.y, c.z});
      if (y < h / 2) {
        const double s0 = std::sin(std::numbers::pi * y / h), s1 = std::sin(std::numbers::pi * (y + 1) / h);
        want += glm::dvec3(c * s.environment.color) * (static_cast<double>(rho) / w * (s1 * s1 - s0 * s0));
      }
    }
  const Tracer t(s);
  Ray down;
  down.origin = {0.2f, 1.0f, 0.1f};
  down.direction = {0, -1, 0};
  const auto hit = t.geometry.intersect(down);
  ASSERT_TRUE(hit);
  Rng rng(4);
  const int n = 20000;
  const auto [mean, err] = mean_and_error(n, [&](int) { return t.tracer.outgoing_radiance(*hit, {0, 1, 0}, rng, 1); });
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(err[c], 0.015 * want[c]);
    EXPECT_NEAR(mean[c], want[c], 4.0 * err[c] + 1e-3 * want[c]) << "channel " << c;
  }
}

// A camera ray reflected by a mirror at 45 degrees into an emissive panel: the radiance is the
// panel's times the mirror's Fresnel reflectance at 45 degrees, exactly (one delta bounce).
Spectrum mirror_view(const Material& mirror, Spectrum le) {
  Scene s;
  s.materials = {mirror, test::lambert_material(glm::vec3(0.0f), le)};
  test::add_mesh(s, test::make_quad({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, 0), "mirror");
  const glm::vec3 ev = glm::normalize(glm::vec3(1, 0, -1)), eu(0, 1, 0);
  test::add_mesh(s, test::make_quad(glm::vec3(2, 0, 2) - 0.5f * eu - 0.5f * ev, eu, ev, 1), "panel");
  const Tracer t(s);
  Ray r;
  r.origin = {-1, 0, 1};
  r.direction = glm::normalize(glm::vec3(1, 0, -1));
  Rng rng(8);
  return t.tracer.radiance(r, rng);
}

TEST(BakeMirror, ReflectsALightOnceWithItsFresnel) {
  const Spectrum le(2.0f, 3.0f, 4.0f);
  const float cos45 = std::sqrt(0.5f);
  Material gold;
  gold.conductor = Conductor{"custom", Spectrum(0.143f, 0.374f, 1.442f), Spectrum(3.983f, 2.385f, 1.603f)};
  gold.perfect_specular = true;
  expect_relative(mirror_view(gold, le), le * fresnel_conductor(cos45, gold.conductor->eta, gold.conductor->k), 1e-4f,
                  "conductor mirror");
  Material glass = test::lambert_material(glm::vec3(0.0f));
  glass.specular_factor = 1.0f;
  glass.ior = 1.5f;
  glass.perfect_specular = true;
  expect_relative(mirror_view(glass, le), le * fresnel_schlick(Spectrum(0.04f), 1.0f, cos45), 1e-4f,
                  "dielectric mirror");
}

TEST(BakeDeterminism, SameSeedSameRadiance) {
  Scene s;
  s.materials.push_back(test::lambert_material(glm::vec3(0.6f), glm::vec3(1.0f)));
  test::add_mesh(s, test::make_inward_box({-1, -1, -1}, {1, 1, 1}, 0), "box");
  PunctualLight bulb;
  bulb.radius = 0.05f;
  s.lights.push_back(bulb);
  const Tracer t(s);
  const SurfaceHit wall = t.geometry.point(0, 0, 1, {0.2f, 0.5f});
  const glm::vec3 w_o = glm::normalize(glm::vec3(0.1f, 0.4f, 1.0f));
  const Spectrum a = trace_outgoing(t, wall, w_o, 64, 123), b = trace_outgoing(t, wall, w_o, 64, 123);
  const Spectrum c = trace_outgoing(t, wall, w_o, 64, 124);
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
  EXPECT_NE(std::memcmp(&a, &c, sizeof a), 0);
  // Per-point streams from derive_seed: the same values whether points run on one thread or
  // on several at once.
  const int points = 8;
  std::vector<Spectrum> serial(points), parallel(points);
  const auto bake = [&](int i) {
    return trace_outgoing(t, t.geometry.point(0, 0, static_cast<std::uint32_t>(i % 12), {0.25f, 0.25f}), w_o, 16,
                          derive_seed(99, static_cast<std::uint64_t>(i)));
  };
  for (int i = 0; i < points; ++i) serial[static_cast<std::size_t>(i)] = bake(i);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      for (int i = k; i < points; i += 4) parallel[static_cast<std::size_t>(i)] = bake(i);
    });
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(std::memcmp(serial.data(), parallel.data(), sizeof(Spectrum) * points), 0);
}

TEST(BakePathTracer, RejectsBadSettings) {
  const Scene s = floor_scene(0.5f);
  const EmbreeScene geometry(s);
  const Lights lights(geometry);
  EXPECT_THROW(PathTracer(geometry, lights, {-1, 3}), std::invalid_argument);
  const PathTracer tracer(geometry, lights);
  Rng rng(1);
  EXPECT_THROW(tracer.outgoing_radiance(geometry.point(0, 0, 0, {0.2f, 0.2f}), {0, 0, 1}, rng, 0),
               std::invalid_argument);
}

} // namespace
} // namespace slf::cook
