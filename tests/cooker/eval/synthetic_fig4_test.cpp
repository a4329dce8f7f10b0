// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/eval/synthetic_fig4.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "slf/math/concentric_map.h"
#include "slf/cook/eval/fig4_scene.h"
#include "slf/math/ycbcr.h"

namespace slf::cook {
namespace {

using namespace fig4;
constexpr double kPi = std::numbers::pi;

glm::dvec3 spherical(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// Midpoint rule over the upper hemisphere in (cos theta, phi), which is uniform in solid angle.
double hemisphere_integral(const std::function<double(glm::dvec3)>& f, int n_mu, int n_phi) {
  double sum = 0.0;
  for (int i = 0; i < n_mu; ++i) {
    const double mu = (i + 0.5) / n_mu;
    const double s = std::sqrt(1.0 - mu * mu);
    for (int j = 0; j < n_phi; ++j) {
      const double phi = 2.0 * kPi * (j + 0.5) / n_phi;
      sum += f({s * std::cos(phi), s * std::sin(phi), mu});
    }
  }
  return sum * 2.0 * kPi / (static_cast<double>(n_mu) * n_phi);
}

// Directional albedo of the specular lobe, integral of f_s cos over wi, by VNDF importance
// sampling on a stratified grid; uses specular_brdf and ggx_vndf_pdf independently.
double specular_albedo(const GlossyMaterial& m, glm::dvec3 wo, int grid) {
  double sum = 0.0;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      const glm::dvec3 h = sample_ggx_vndf(wo, m.alpha, {(i + 0.5) / grid, (j + 0.5) / grid});
      const glm::dvec3 wi = 2.0 * glm::dot(wo, h) * h - wo;
      if (wi.z <= 0.0) continue;
      sum += specular_brdf(m, wi, wo) * wi.z / ggx_vndf_pdf(wo, wi, m.alpha);
    }
  return sum / (static_cast<double>(grid) * grid);
}

// ---- BRDF --------------------------------------------------------------------------------

TEST(Fig4Brdf, GgxDistributionIsNormalised) {
  // 2 pi * integral of D(mu) mu dmu, in s = 1 - mu on a geometric grid: the peak at mu = 1 is
  // only ~alpha^2 / 2 wide in s.
  for (double alpha : {1.0, 0.5, 0.05, 0.005}) {
    const int k = 20000;
    const double s0 = 1e-14;
    double sum = 0.0, prev_s = 0.0, prev_f = ggx_d(1.0, alpha);
    for (int i = 0; i <= k; ++i) {
      const double s = s0 * std::pow(1.0 / s0, static_cast<double>(i) / k);
      const double f = ggx_d(1.0 - s, alpha) * (1.0 - s);
      sum += 0.5 * (f + prev_f) * (s - prev_s);
      prev_s = s;
      prev_f = f;
    }
    EXPECT_NEAR(2.0 * kPi * sum, 1.0, 1e-4) << "alpha " << alpha;
  }
}

TEST(Fig4Brdf, SpecularMatchesTheMicrofacetFormula) {
  Rng rng(7);
  for (double alpha : {0.5, 0.05, 0.005}) {
    GlossyMaterial m;
    m.alpha = alpha;
    for (int t = 0; t < 200; ++t) {
      const glm::dvec3 wi = spherical(std::acos(rng.uniform()), 2.0 * kPi * rng.uniform());
      const glm::dvec3 wo = spherical(std::acos(rng.uniform()), 2.0 * kPi * rng.uniform());
      const glm::dvec3 h = glm::normalize(wi + wo);
      const double expected = ggx_d(h.z, alpha) * smith_g2(wi.z, wo.z, alpha) *
                              fresnel_schlick(m.f0, glm::dot(wi, h)) / (4.0 * wi.z * wo.z);
      EXPECT_NEAR(specular_brdf(m, wi, wo), expected, 1e-9 * expected + 1e-300);
    }
  }
}

TEST(Fig4Brdf, IsReciprocal) {
  Rng rng(11);
  for (double alpha : {1.0, 0.5, 0.05, 0.005}) {
    GlossyMaterial m;
    m.alpha = alpha;
    for (int t = 0; t < 200; ++t) {
      const glm::dvec3 a = spherical(std::acos(rng.uniform()), 2.0 * kPi * rng.uniform());
      const glm::dvec3 b = spherical(std::acos(rng.uniform()), 2.0 * kPi * rng.uniform());
      const glm::dvec3 fab = glossy_brdf(m, a, b), fba = glossy_brdf(m, b, a);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(fab[c], fba[c], 1e-12 * fab[c]) << "alpha " << alpha;
    }
  }
}

TEST(Fig4Brdf, VndfDensityIsNormalisedAndMatchesItsSampler) {
  const double alpha = 0.5;
  const glm::dvec3 wo = spherical(std::acos(0.6), 0.3);
  // The density over all reflected directions (both hemispheres) integrates to 1.
  const int n_mu = 2000, n_phi = 1000;
  double total = 0.0;
  for (int i = 0; i < n_mu; ++i) {
    const double mu = -1.0 + 2.0 * (i + 0.5) / n_mu;
    const double s = std::sqrt(1.0 - mu * mu);
    for (int j = 0; j < n_phi; ++j) {
      const double phi = 2.0 * kPi * (j + 0.5) / n_phi;
      total += ggx_vndf_pdf(wo, {s * std::cos(phi), s * std::sin(phi), mu}, alpha);
    }
  }
  EXPECT_NEAR(total * 4.0 * kPi / (static_cast<double>(n_mu) * n_phi), 1.0, 2e-3);
  // And it is the sampler's density: E[wi.z / pdf] over upper-hemisphere samples = pi.
  const int grid = 512;
  double sum = 0.0;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      const glm::dvec3 h = sample_ggx_vndf(wo, alpha, {(i + 0.5) / grid, (j + 0.5) / grid});
      EXPECT_NEAR(glm::length(h), 1.0, 1e-12);
      const glm::dvec3 wi = 2.0 * glm::dot(wo, h) * h - wo;
      if (wi.z > 0.0) sum += wi.z / ggx_vndf_pdf(wo, wi, alpha);
    }
  EXPECT_NEAR(sum / (static_cast<double>(grid) * grid), kPi, 0.02 * kPi);
}

TEST(Fig4Brdf, WhiteFurnaceReflectsAtMostAllEnergy) {
  for (double alpha : {1.0, 0.5, 0.05, 0.005}) {
    GlossyMaterial m;
    m.alpha = alpha;
    m.albedo = glm::dvec3(1.0);
    for (double mu : {1.0, 0.7, 0.3, 0.1, 0.02}) {
      const glm::dvec3 wo{std::sqrt(1.0 - mu * mu), 0.0, mu};
      const double spec = specular_albedo(m, wo, 256);
      // Ashikhmin & Shirley's normalisation: the diffuse albedo is (1 - F0) falloff(mu_o).
      const double diff = hemisphere_integral([&](glm::dvec3 wi) { return diffuse_brdf(m, wi, wo).x * wi.z; }, 400, 64);
      EXPECT_NEAR(diff, (1.0 - m.f0) * diffuse_falloff(mu), 1e-4) << "alpha " << alpha << " mu " << mu;
      EXPECT_GT(spec, 0.2 * m.f0) << "alpha " << alpha << " mu " << mu;
      EXPECT_LE(spec + diff, 1.0) << "alpha " << alpha << " mu " << mu;
      // A perfect mirror layer (F = 1) of a smooth surface reflects nearly everything: it loses
      // only what masking-shadowing takes and the lobe's tail reflected below the horizon
      // (GGX: P(tan theta_h > t) = alpha^2 / (alpha^2 + t^2), a few percent at alpha = 0.05
      // and mu = 0.3).
      GlossyMaterial mirror = m;
      mirror.f0 = 1.0;
      const double e = specular_albedo(mirror, wo, 256);
      EXPECT_LE(e, 1.0 + 1e-12);
      if (alpha <= 0.05 && mu >= 0.3) {
        EXPECT_GT(e, 1.0 - 0.5 * alpha - 0.005) << "alpha " << alpha << " mu " << mu;
      }
    }
  }
  // The same albedo by plain quadrature where the lobe is smooth enough for it: the BRDF and
  // the sampler's density agree.
  GlossyMaterial m;
  m.alpha = 0.5;
  for (double mu : {1.0, 0.5}) {
    const glm::dvec3 wo{std::sqrt(1.0 - mu * mu), 0.0, mu};
    const double quad = hemisphere_integral([&](glm::dvec3 wi) { return specular_brdf(m, wi, wo) * wi.z; }, 1000, 500);
    EXPECT_NEAR(specular_albedo(m, wo, 256), quad, 0.005 * quad) << "mu " << mu;
  }
}

// ---- lighting ----------------------------------------------------------------------------

// A point at the origin whose tangent frame is the world frame (normal +z).
const TangentFrame kWorldFrame{};

TEST(Fig4Lighting, IrradianceMatchesTheSphereFormFactor) {
  const double r = 0.12, d = 4.0;
  const glm::dvec3 radiance{2.0, 3.0, 4.0};
  const HammersleySet set(256);
  Rng rng(3);
  // Fully above the horizon, a sphere light gives E = pi L (r/d)^2 cos(theta), exactly.
  for (double theta : {0.0, 0.5, kPi / 3.0}) {
    const SphereLight light{d * spherical(theta, 1.0), r, radiance};
    const glm::dvec3 e = light_irradiance(light_cone(light, {0, 0, 0}, kWorldFrame), set, rng);
    for (int c = 0; c < 3; ++c) {
      const double expected = kPi * radiance[c] * (r / d) * (r / d) * std::cos(theta);
      EXPECT_NEAR(e[c], expected, 1e-4 * expected) << "theta " << theta;
    }
  }
  // Centred on the horizon, half the disc is visible: E ~ L * 2 delta^3 / 3 for a small light.
  const SphereLight horizon{{d, 0.0, 0.0}, r, radiance};
  const double delta = std::asin(r / d);
  const glm::dvec3 e = light_irradiance(light_cone(horizon, {0, 0, 0}, kWorldFrame), HammersleySet(4096), rng);
  EXPECT_NEAR(e.x, radiance.x * 2.0 * delta * delta * delta / 3.0, 0.01 * e.x);
  // Below the horizon: self-shadowed.
  const LightCone below = light_cone({{0.0, 0.0, -d}, r, radiance}, {0, 0, 0}, kWorldFrame);
  EXPECT_FALSE(below.visible);
  EXPECT_EQ(light_irradiance(below, set, rng), glm::dvec3(0.0));
}

TEST(Fig4Lighting, DiffuseRadianceOfAPointFacingALight) {
  Fig4Scene scene = make_fig4_scene(0.005);
  const double r = scene.lights[0].radius, d = 4.0;
  scene.lights[0].centre = {0.0, 0.0, d};
  scene.lights[1].centre = {0.0, 3.0, -4.0}; // both below the point's horizon
  scene.lights[2].centre = {1.0, 0.0, -4.0};
  Rng rng(5);
  const PointLighting point = prepare_point(scene, {0, 0, 0}, kWorldFrame, HammersleySet(1024), rng);
  EXPECT_FALSE(point.cones[1].visible);
  EXPECT_FALSE(point.cones[2].visible);
  const glm::dvec3 up{0.0, 0.0, 1.0};
  const glm::dvec3 wo = spherical(0.5, 2.0);
  // f_d * L_e * cos(theta_i) * solid angle, with the light at the zenith (cos = 1).
  const glm::dvec3 expected = diffuse_brdf(scene.material, up, wo) * scene.lights[0].radiance * (kPi * (r / d) * (r / d));
  const glm::dvec3 got = diffuse_radiance(point, wo);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(got[c], expected[c], 1e-3 * expected[c]);
    // Near-Lambertian: within 10% of albedo / pi * E.
    const double lambert = scene.material.albedo[c] / kPi * scene.lights[0].radiance[c] * kPi * (r / d) * (r / d);
    EXPECT_NEAR(got[c], lambert, 0.1 * lambert);
  }
  // Far from the mirror direction (the normal) a sharp lobe adds nothing visible.
  const glm::dvec3 lo = outgoing_radiance(scene, point, wo, HammersleySet(16), rng);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(lo[c], got[c], 1e-3 * got[c]);
}

// integral over the cone of f_s(wi, wo) wi.z dwi on a fine polar grid about the cone's axis.
double specular_by_quadrature(const GlossyMaterial& m, const LightCone& cone, glm::dvec3 wo, int n) {
  const double delta = std::acos(cone.cos_max);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = delta * (i + 0.5) / n;
    for (int j = 0; j < n; ++j) {
      const double phi = 2.0 * kPi * (j + 0.5) / n;
      const glm::dvec3 wi = cone.t * (std::sin(t) * std::cos(phi)) + cone.b * (std::sin(t) * std::sin(phi)) +
                            cone.axis * std::cos(t);
      sum += specular_brdf(m, wi, wo) * std::max(wi.z, 0.0) * std::sin(t);
    }
  }
  return sum * (delta / n) * (2.0 * kPi / n);
}

TEST(Fig4Lighting, SpecularMisMatchesQuadratureOverTheLight) {
  const SphereLight light{4.0 * spherical(0.5, 0.0), 0.12, glm::dvec3(1.0)};
  const LightCone cone = light_cone(light, {0, 0, 0}, kWorldFrame);
  const double delta = std::acos(cone.cos_max);
  const HammersleySet set(32);
  for (double alpha : {0.5, 0.05, 0.005}) {
    GlossyMaterial m;
    m.alpha = alpha;
    // The mirror direction of the light's centre, and one beside it where only part of the
    // light falls into a sharp lobe.
    for (double offset : {0.0, 0.8 * delta}) {
      const glm::dvec3 wo = spherical(0.5 + offset, kPi);
      const double expected = specular_by_quadrature(m, cone, wo, 1200);
      const OutgoingDirection o = outgoing_direction(wo, alpha);
      double mean = 0.0;
      const int runs = 16;
      for (int k = 0; k < runs; ++k) {
        Rng rng(derive_seed(9, static_cast<std::uint64_t>(k)));
        mean += light_specular(m, cone, o, set, rng).x / runs;
      }
      EXPECT_NEAR(mean, expected, 0.01 * expected) << "alpha " << alpha << " offset " << offset;
    }
  }
}

TEST(Fig4Lighting, CellRadianceIsTheMeanOverTheCell) {
  // Where the lobe is wide, the 4D cell estimator agrees with the mean of per-direction
  // estimates on a fine grid of directions in the cell.
  const Fig4Scene scene = make_fig4_scene(0.5);
  const glm::dvec3 p = glm::normalize(glm::dvec3(1.0, 1.0, 0.5));
  const TangentFrame frame = frame_from_normal(glm::vec3(p));
  Rng rng(17);
  const PointLighting point = prepare_point(scene, p, frame, HammersleySet(256), rng);
  const CellSampling cell{8, 4, 3, 1, 4};
  const glm::dvec3 got = cell_radiance(scene, point, cell, HammersleySet(64), rng);
  glm::dvec3 mean(0.0);
  const int g = 16;
  const HammersleySet set(64);
  for (int a = 0; a < g; ++a)
    for (int b = 0; b < g; ++b) {
      const glm::vec2 s{(static_cast<float>(a) + 0.5f) / g, (static_cast<float>(b) + 0.5f) / g};
      mean += outgoing_radiance(scene, point, glm::dvec3(cell_direction(8, 4, 3, 1, s)), set, rng) / double(g * g);
    }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], mean[c], 0.01 * mean[c]);
}

// ---- the scene ---------------------------------------------------------------------------

TEST(Fig4Scene, LightsAreAboveTheGroundAndNeverOccludeEachOther) {
  const Fig4Scene scene = make_fig4_scene(0.05);
  for (const SphereLight& l : scene.lights) {
    EXPECT_GT(l.centre.y - l.radius, kGroundY);
    EXPECT_GT(glm::length(l.centre), 1.0 + l.radius);
  }
  // From every point of the sphere, each pair of lights is seen further apart than the sum of
  // their angular radii, so no light hides (part of) another.
  double min_gap = std::numeric_limits<double>::max();
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 100; ++j) {
      const double cos_t = 1.0 - 2.0 * (j + 0.5) / 100, sin_t = std::sqrt(1.0 - cos_t * cos_t);
      const double phi = 2.0 * kPi * (i + 0.5) / 200;
      const glm::dvec3 p{sin_t * std::cos(phi), cos_t, sin_t * std::sin(phi)};
      for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t b = a + 1; b < 3; ++b) {
          const glm::dvec3 da = scene.lights[a].centre - p, db = scene.lights[b].centre - p;
          const double angle = std::acos(glm::dot(glm::normalize(da), glm::normalize(db)));
          const double radii = std::asin(scene.lights[a].radius / glm::length(da)) +
                               std::asin(scene.lights[b].radius / glm::length(db));
          min_gap = std::min(min_gap, angle - radii);
        }
    }
  EXPECT_GT(min_gap, 0.5);
  // The peak is the brightest light's luminance (the warm one).
  EXPECT_NEAR(peak_luminance(scene), rgb_to_ycbcr(glm::vec3(scene.lights[0].radiance)).x, 1e-5);
}

// ---- make_fig4_sphere --------------------------------------------------------------------

Fig4Params small_params(double roughness) {
  Fig4Params p;
  p.roughness = roughness;
  p.spatial = 6;
  p.m1 = 16;
  p.m2 = 8;
  p.cell_samples = 2;
  p.light_samples = 4;
  return p;
}

TEST(Fig4Sphere, OutputIsBitIdenticalForAnyThreadCount) {
  Fig4Params p = small_params(0.005);
  p.threads = 1;
  const RawSlf one = make_fig4_sphere(p);
  p.threads = 2;
  const RawSlf two = make_fig4_sphere(p);
  p.threads = 0;
  const RawSlf all = make_fig4_sphere(p);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(one.planes[k].values, two.planes[k].values) << kPlaneNames[k];
    EXPECT_EQ(one.planes[k].values, all.planes[k].values) << kPlaneNames[k];
  }
  p.seed = 2;
  EXPECT_NE(make_fig4_sphere(p).planes[0].values, one.planes[0].values);
}

// Median over the HRDFs that see any light of max / mean of Y.
double median_peak_to_mean(const RawSlf& slf) {
  std::vector<double> ratios;
  for (std::size_t i = 0; i < slf.n; ++i) {
    const auto h = slf.plane(PlaneId::y).hrdf(i);
    double mx = 0.0, sum = 0.0;
    for (float v : h) {
      mx = std::max(mx, static_cast<double>(v));
      sum += v;
    }
    if (sum > 0.0) ratios.push_back(mx / (sum / static_cast<double>(h.size())));
  }
  std::sort(ratios.begin(), ratios.end());
  return ratios.empty() ? 0.0 : ratios[ratios.size() / 2];
}

TEST(Fig4Sphere, HighlightsSharpenAsRoughnessFalls) {
  // The paper's point: lower roughness, higher-frequency HRDFs. At 32 x 16 (the paper's
  // resolution) a cell is ~0.11 rad wide, so even alpha = 0.005 is resolved from 0.05.
  std::vector<double> ratio;
  for (double alpha : {0.5, 0.05, 0.005}) {
    Fig4Params p = small_params(alpha);
    p.spatial = 4;
    p.m1 = 32;
    p.m2 = 16;
    ratio.push_back(median_peak_to_mean(make_fig4_sphere(p)));
  }
  EXPECT_GT(ratio[1], 3.0 * ratio[0]) << ratio[0] << " " << ratio[1];
  EXPECT_GT(ratio[2], 1.5 * ratio[1]) << ratio[1] << " " << ratio[2];
}

TEST(Fig4Sphere, ValuesArePhysical) {
  const Fig4Params p = small_params(0.05);
  const RawSlf slf = make_fig4_sphere(p);
  EXPECT_EQ(slf.name, "fig4_sphere_a0.05");
  EXPECT_EQ(slf.n, 36u);
  EXPECT_EQ(slf.m1, 16);
  EXPECT_EQ(slf.m2, 8);
  const Fig4Scene scene = make_fig4_scene(p.roughness);
  EXPECT_FLOAT_EQ(slf.peak, static_cast<float>(peak_luminance(scene)));
  float max_y = 0.0f;
  for (std::size_t i = 0; i < slf.n; ++i)
    for (int a = 0; a < slf.m1; ++a)
      for (int b = 0; b < slf.m2; ++b) {
        const glm::vec3 rgb = slf.rgb(i, a, b);
        for (int c = 0; c < 3; ++c) {
          EXPECT_TRUE(std::isfinite(rgb[c]));
          EXPECT_GE(rgb[c], -1e-6f * (1.0f + slf.plane(PlaneId::y).at(i, a, b)));
        }
        max_y = std::max(max_y, slf.plane(PlaneId::y).at(i, a, b));
      }
  EXPECT_GT(max_y, 0.0f);
  EXPECT_LT(max_y, slf.peak);
}

TEST(Fig4Sphere, PointsFacingAwayFromEveryLightAreBlack) {
  // Self-shadowing: the HRDFs of points that see no light are exactly zero, the others not.
  Fig4Params p = small_params(0.05);
  p.spatial = 8;
  const RawSlf slf = make_fig4_sphere(p);
  const Fig4Scene scene = make_fig4_scene(p.roughness);
  int dark = 0;
  for (std::size_t idx = 0; idx < slf.n; ++idx) {
    const double i = static_cast<double>(idx % 8), j = static_cast<double>(idx / 8);
    const double phi = 2.0 * kPi * (i + 0.5) / 8, cos_t = 1.0 - 2.0 * (j + 0.5) / 8;
    const double sin_t = std::sqrt(1.0 - cos_t * cos_t);
    const glm::dvec3 n{sin_t * std::cos(phi), cos_t, sin_t * std::sin(phi)};
    bool sees_light = false;
    for (const SphereLight& l : scene.lights) {
      const glm::dvec3 to = l.centre - n;
      sees_light |= glm::dot(to, n) / glm::length(to) > -l.radius / glm::length(to);
    }
    double sum = 0.0;
    for (float v : slf.plane(PlaneId::y).hrdf(idx)) sum += v;
    if (sees_light) {
      EXPECT_GT(sum, 0.0) << "point " << idx;
    } else {
      EXPECT_EQ(sum, 0.0) << "point " << idx;
      ++dark;
    }
  }
  EXPECT_GT(dark, 0); // the bottom, next to the ground, sees no light
}

TEST(Fig4Sphere, RejectsBadParameters) {
  struct Case {
    const char* name;
    std::function<void(Fig4Params&)> set;
  };
  const std::vector<Case> cases{
      {"roughness", [](Fig4Params& p) { p.roughness = 0.0; }},
      {"roughness", [](Fig4Params& p) { p.roughness = 1.5; }},
      {"roughness", [](Fig4Params& p) { p.roughness = std::nan(""); }},
      {"spatial", [](Fig4Params& p) { p.spatial = 0; }},
      {"spatial", [](Fig4Params& p) { p.spatial = 1025; }},
      {"m1", [](Fig4Params& p) { p.m1 = 0; }},
      {"m2", [](Fig4Params& p) { p.m2 = 257; }},
      {"cell_samples", [](Fig4Params& p) { p.cell_samples = 0; }},
      {"cell_samples", [](Fig4Params& p) { p.cell_samples = 17; }},
      {"light_samples", [](Fig4Params& p) { p.light_samples = -3; }},
      {"light_samples", [](Fig4Params& p) { p.light_samples = 1025; }},
  };
  for (const Case& c : cases) {
    Fig4Params p = small_params(0.05);
    c.set(p);
    try {
      make_fig4_sphere(p);
      ADD_FAILURE() << c.name << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.name), std::string::npos) << what;
      EXPECT_NE(what.find("outside"), std::string::npos) << what;
    }
  }
}

} // namespace
} // namespace slf::cook
