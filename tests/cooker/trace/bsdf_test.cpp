// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/trace/bsdf.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "slf/math/concentric_map.h"
#include "slf/cook/eval/fig4_scene.h"
#include "slf/cook/common/random.h"

namespace slf::cook {
namespace {

constexpr double kPi = std::numbers::pi;

struct Named {
  std::string name;
  Bsdf bsdf;
};

// The BSDFs the property tests run on: every lobe kind and the glTF combination.
std::vector<Named> test_bsdfs() {
  std::vector<Named> out;
  out.push_back({"lambert", lambert_bsdf(Spectrum(0.9f, 0.5f, 0.2f))});
  for (float alpha : {0.05f, 0.2f, 0.6f, 1.0f}) {
    out.push_back({"ggx F=1 alpha " + std::to_string(alpha), schlick_bsdf(Spectrum(1.0f), 1.0f, alpha, false)});
    out.push_back({"gold alpha " + std::to_string(alpha),
                   conductor_bsdf(Spectrum(0.143f, 0.374f, 1.442f), Spectrum(3.983f, 2.385f, 1.603f), alpha, false)});
    Material m;
    m.base_color_factor = glm::vec4(1.0f);
    m.metallic_factor = 0.3f;
    m.roughness_factor = std::sqrt(alpha);
    out.push_back({"gltf alpha " + std::to_string(alpha), evaluate_material(m, {}, {})});
    m.metallic_factor = 0.0f; // the Ashikhmin-Shirley diffuse under a Schlick layer, rho = 1
    out.push_back({"gltf dielectric alpha " + std::to_string(alpha), evaluate_material(m, {}, {})});
  }
  return out;
}

// Equal-area quadrature over the hemisphere: every cell of square_to_hemisphere's n x n grid
// has solid angle 2 pi / n^2 (concentric_map.h).
template <class F> auto hemisphere_integral(int n, F f) {
  decltype(f(glm::vec3(0.0f))) sum{};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      sum += f(square_to_hemisphere({(static_cast<float>(i) + 0.5f) / static_cast<float>(n),
                                     (static_cast<float>(j) + 0.5f) / static_cast<float>(n)}));
  return sum * (2.0 * kPi / (static_cast<double>(n) * n));
}

glm::vec3 direction(float cos_t, float phi) {
  const float s = std::sqrt(1.0f - cos_t * cos_t);
  return {s * std::cos(phi), s * std::sin(phi), cos_t};
}

TEST(BakeBsdf, GgxNdfProjectedIntegralIsOne) {
  // integral of D(h) cos(theta_h) dw = 2 pi integral_0^1 D(c) c dc, with s = 1 - c on a log
  // grid (midpoint rule in ln s) to resolve the peak of small alphas.
  for (double alpha : {0.01, 0.05, 0.2, 0.5, 1.0}) {
    const int n = 40000;
    const double ln_lo = std::log(1e-12), ln_hi = 0.0, step = (ln_hi - ln_lo) / n;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double s = std::exp(ln_lo + (i + 0.5) * step);
      const double c = 1.0 - s;
      sum += ggx_d(c, alpha) * c * s * step;
    }
    EXPECT_NEAR(2.0 * kPi * sum, 1.0, 1e-3) << "alpha " << alpha;
  }
}

TEST(BakeBsdf, DirectionalAlbedoAtMostOne) {
  for (const Named& b : test_bsdfs()) {
    for (float cos_o : {1.0f, 0.7f, 0.3f, 0.1f}) {
      const glm::vec3 wo = direction(cos_o, 0.3f);
      const glm::dvec3 a =
          hemisphere_integral(400, [&](glm::vec3 wi) { return glm::dvec3(b.bsdf.eval(wo, wi) * wi.z); });
      for (int c = 0; c < 3; ++c) EXPECT_LE(a[c], 1.0 + 2e-3) << b.name << " cos_o " << cos_o << " channel " << c;
      // Not vacuous: a white GGX lobe with F = 1 loses little energy at moderate roughness
      // (Heitz 2014, Fig. 18), and Lambert keeps all of rho.
      if (b.name.rfind("ggx F=1 alpha 0.2", 0) == 0 && cos_o >= 0.7f) {
        EXPECT_GT(a[0], 0.9) << b.name;
      }
      if (b.name == "lambert") {
        EXPECT_NEAR(a[0], 0.9, 2e-3);
      }
    }
  }
}

TEST(BakeBsdf, Reciprocal) {
  Rng rng(7);
  for (const Named& b : test_bsdfs()) {
    for (int i = 0; i < 200; ++i) {
      const glm::vec3 wi = direction(static_cast<float>(0.05 + 0.95 * rng.uniform()), static_cast<float>(2 * kPi * rng.uniform()));
      const glm::vec3 wo = direction(static_cast<float>(0.05 + 0.95 * rng.uniform()), static_cast<float>(2 * kPi * rng.uniform()));
      const Spectrum f1 = b.bsdf.eval(wo, wi), f2 = b.bsdf.eval(wi, wo);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(f1[c], f2[c], 1e-4f * std::max(1.0f, f1[c])) << b.name;
    }
  }
}

TEST(BakeBsdf, SamplingMatchesPdf) {
  // For each BSDF and wo: (1) sample() reports pdf(wo, wi) and weight = f cos / pdf; (2) the
  // pdf's hemisphere integral P is at most 1 and equals the fraction of successful samples;
  // (3) the samples fall into the cells of an 8 x 8 equal-area grid as often as the pdf says.
  const int cells = 8, quad = 256, n = 20000;
  for (const Named& b : test_bsdfs()) {
    for (float cos_o : {0.9f, 0.4f}) {
      const glm::vec3 wo = direction(cos_o, 1.0f);
      std::vector<double> expected(static_cast<std::size_t>(cells * cells), 0.0);
      const double cell_omega = 2.0 * kPi / (static_cast<double>(quad) * quad);
      double total = 0.0;
      for (int i = 0; i < quad; ++i)
        for (int j = 0; j < quad; ++j) {
          const double p = b.bsdf.pdf(wo, square_to_hemisphere({(i + 0.5f) / quad, (j + 0.5f) / quad})) * cell_omega;
          expected[static_cast<std::size_t>((i * cells / quad) * cells + j * cells / quad)] += p;
          total += p;
        }
      EXPECT_LE(total, 1.0 + 5e-3) << b.name;

      std::vector<double> observed(expected.size(), 0.0);
      Rng rng(derive_seed(11, static_cast<std::uint64_t>(cos_o * 100)));
      int ok = 0;
      for (int s = 0; s < n; ++s) {
        const glm::vec2 u(static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform()));
        const auto bs = b.bsdf.sample(wo, u, static_cast<float>(rng.uniform()));
        if (!bs) continue;
        ++ok;
        ASSERT_FALSE(bs->delta);
        const float pdf = b.bsdf.pdf(wo, bs->wi);
        ASSERT_NEAR(bs->pdf, pdf, 1e-4f * pdf) << b.name;
        const Spectrum w = b.bsdf.eval(wo, bs->wi) * (bs->wi.z / pdf);
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(bs->weight[c], w[c], 1e-4f * std::max(1.0f, w[c])) << b.name;
        const glm::vec2 sq = hemisphere_to_square(bs->wi);
        const int ci = std::min(cells - 1, static_cast<int>(sq.x * cells));
        const int cj = std::min(cells - 1, static_cast<int>(sq.y * cells));
        observed[static_cast<std::size_t>(ci * cells + cj)] += 1.0 / n;
      }
      const double frac = static_cast<double>(ok) / n;
      EXPECT_NEAR(frac, total, 4.0 * std::sqrt(std::max(0.0, total * (1.0 - total)) / n) + 3e-3) << b.name << " cos_o " << cos_o;
      for (std::size_t c = 0; c < expected.size(); ++c)
        EXPECT_NEAR(observed[c], expected[c], 5.0 * std::sqrt(expected[c] / n) + 2e-3) << b.name << " cell " << c;
    }
  }
}

// eval_pdf shares the half vector, D and the lobe choice between f and the density; it must
// be bit-identical to eval and pdf called separately (the path tracer's results rely on it),
// including below the horizon, at grazing angles and for the mirror's smooth part.
TEST(BakeBsdf, EvalPdfEqualsEvalAndPdfBitForBit) {
  std::vector<Named> bsdfs = test_bsdfs();
  bsdfs.push_back({"mirror gold", conductor_bsdf(Spectrum(0.143f, 0.374f, 1.442f), Spectrum(3.983f, 2.385f, 1.603f), 0.1f, true)});
  Rng rng(77);
  const auto u = [&] { return static_cast<float>(rng.uniform()); };
  for (const Named& b : bsdfs)
    for (int i = 0; i < 2000; ++i) {
      const glm::vec3 wo = direction(i % 7 == 0 ? 1e-4f : 2.0f * u() - 0.2f, 6.2831853f * u());
      const glm::vec3 wi = direction(i % 11 == 0 ? 1e-4f : 2.0f * u() - 0.2f, 6.2831853f * u());
      const glm::vec3 wo_n = glm::normalize(wo), wi_n = glm::normalize(wi);
      float pdf = -1.0f;
      const Spectrum f = b.bsdf.eval_pdf(wo_n, wi_n, pdf);
      const Spectrum f_ref = b.bsdf.eval(wo_n, wi_n);
      const float pdf_ref = b.bsdf.pdf(wo_n, wi_n);
      for (int c = 0; c < 3; ++c) ASSERT_EQ(f[c], f_ref[c]) << b.name << " sample " << i;
      ASSERT_EQ(pdf, pdf_ref) << b.name << " sample " << i;
    }
}

TEST(BakeBsdf, CoupledGlossyMatchesTheFig4Brdf) {
  // Coupled diffuse + white Schlick GGX is the synthetic Figure 4 scene's BRDF
  // (fig4_scene.h), written independently there in double precision.
  Rng rng(3);
  for (double alpha : {0.02, 0.1, 0.5}) {
    fig4::GlossyMaterial g;
    g.alpha = alpha;
    Bsdf b;
    b.coupled = Spectrum(glm::dvec3(g.albedo));
    b.coupled_rs = static_cast<float>(g.f0);
    b.fresnel = Bsdf::Fresnel::schlick;
    b.f0 = Spectrum(static_cast<float>(g.f0));
    b.f90 = 1.0f;
    b.alpha = static_cast<float>(alpha);
    for (int i = 0; i < 100; ++i) {
      const glm::vec3 wi = direction(static_cast<float>(0.05 + 0.95 * rng.uniform()), static_cast<float>(2 * kPi * rng.uniform()));
      const glm::vec3 wo = direction(static_cast<float>(0.05 + 0.95 * rng.uniform()), static_cast<float>(2 * kPi * rng.uniform()));
      const glm::dvec3 want = fig4::glossy_brdf(g, glm::dvec3(wi), glm::dvec3(wo));
      const Spectrum got = b.eval(wo, wi);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-4 * std::max(1.0, want[c])) << "alpha " << alpha;
    }
  }
}

TEST(BakeBsdf, ConductorFresnelAtNormalIncidence) {
  const Spectrum eta(0.143f, 0.374f, 1.442f), k(3.983f, 2.385f, 1.603f);
  const Spectrum f = fresnel_conductor(1.0f, eta, k);
  for (int c = 0; c < 3; ++c) {
    const float e = eta[c], kk = k[c];
    EXPECT_NEAR(f[c], ((e - 1) * (e - 1) + kk * kk) / ((e + 1) * (e + 1) + kk * kk), 1e-5f);
  }
  // k = 0 is a dielectric: ((n - 1) / (n + 1))^2; grazing incidence reflects everything.
  EXPECT_NEAR(fresnel_conductor(1.0f, Spectrum(1.5f), Spectrum(0.0f)).x, 0.04f, 1e-6f);
  EXPECT_NEAR(fresnel_conductor(0.0f, eta, k).y, 1.0f, 1e-5f);
  // Metals dip below their normal reflectance towards grazing before rising (PBRT Fig. 9.7).
  EXPECT_LT(fresnel_conductor(0.5f, eta, k).x, 1.0f);
}

TEST(BakeBsdf, MaterialEvaluation) {
  Material m;
  m.base_color_factor = glm::vec4(0.5f, 0.6f, 0.7f, 1.0f);
  m.metallic_factor = 0.0f;
  m.specular_factor = 0.0f;
  Bsdf b = evaluate_material(m, {}, {});
  EXPECT_EQ(b.fresnel, Bsdf::Fresnel::none);
  EXPECT_FLOAT_EQ(b.lambert.y, 0.6f);
  EXPECT_FLOAT_EQ(b.coupled.y, 0.0f);

  m.specular_factor = 1.0f;
  m.ior = 1.5f;
  m.roughness_factor = 0.5f;
  b = evaluate_material(m, {}, {});
  EXPECT_EQ(b.fresnel, Bsdf::Fresnel::schlick);
  EXPECT_NEAR(b.f0.x, 0.04f, 1e-6f);
  EXPECT_FLOAT_EQ(b.alpha, 0.25f);
  EXPECT_FLOAT_EQ(b.coupled.z, 0.7f);

  m.metallic_factor = 1.0f;
  b = evaluate_material(m, {}, {});
  EXPECT_FLOAT_EQ(b.f0.x, 0.5f);
  EXPECT_FLOAT_EQ(b.lambert.x + b.coupled.x, 0.0f);

  m.conductor = Conductor{"custom", Spectrum(0.2f), Spectrum(3.0f)};
  m.perfect_specular = true;
  b = evaluate_material(m, {}, {});
  EXPECT_EQ(b.fresnel, Bsdf::Fresnel::conductor);
  EXPECT_TRUE(b.has_delta());
  EXPECT_FALSE(b.has_smooth());
  const auto s = b.sample(direction(0.6f, 0.2f), {0.3f, 0.3f}, 0.5f);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->delta);
  EXPECT_NEAR(s->wi.z, 0.6f, 1e-6f);
  EXPECT_NEAR(s->weight.x, fresnel_conductor(0.6f, Spectrum(0.2f), Spectrum(3.0f)).x, 1e-6f);
}

TEST(BakeBsdf, MaterialTextures) {
  // 2 x 1 images: texture lookups go through slf::cook::sample with the material's texcoord.
  std::vector<Image> images(2);
  images[0].width = 2;
  images[0].height = 1;
  images[0].rgba = {255, 0, 0, 255, 0, 255, 0, 255}; // red | green (sRGB; 255 and 0 are exact)
  images[1].width = 2;
  images[1].height = 1;
  images[1].rgba = {0, 255, 0, 255, 0, 0, 255, 255}; // roughness 1 metallic 0 | roughness 0 metallic 1
  Material m;
  m.base_color_factor = glm::vec4(0.5f);
  m.base_color_texture.image = 0;
  m.base_color_texture.srgb = true;
  m.base_color_texture.nearest = true;
  m.metallic_roughness_texture.image = 1;
  m.metallic_roughness_texture.texcoord = 1;
  m.metallic_roughness_texture.nearest = true;
  m.emissive_factor = glm::vec3(2.0f);
  m.emissive_texture = m.base_color_texture;
  MaterialInputs in;
  in.uv[0] = {0.25f, 0.5f}; // red texel of the base colour
  in.uv[1] = {0.75f, 0.5f}; // metallic, smooth
  in.color = glm::vec4(1.0f, 1.0f, 0.5f, 1.0f);
  const Bsdf b = evaluate_material(m, images, in);
  EXPECT_NEAR(b.f0.x, 0.5f, 1e-6f); // metal: F0 = base colour = 0.5 * red
  EXPECT_NEAR(b.f0.y, 0.0f, 1e-6f);
  EXPECT_FLOAT_EQ(b.alpha, kMinGgxAlpha);
  const Spectrum e = emitted_radiance(m, images, in);
  EXPECT_NEAR(e.x, 2.0f, 1e-6f);
  EXPECT_NEAR(e.y, 0.0f, 1e-6f);
  in.uv[0] = {0.75f, 0.5f};
  in.uv[1] = {0.25f, 0.5f};
  const Bsdf d = evaluate_material(m, images, in);
  EXPECT_NEAR(d.alpha, 1.0f, 1e-6f);
  EXPECT_NEAR(d.coupled.y, 0.5f, 1e-6f); // dielectric, specular weight 1: green * factor
  EXPECT_NEAR(d.coupled.z, 0.0f, 1e-6f);
}

TEST(BakeBsdf, NormalMapTiltsTheFrame) {
  std::vector<Image> images(1);
  images[0].width = 1;
  images[0].height = 1;
  images[0].rgba = {255, 128, 128, 255}; // tangent-space (1, ~0, ~0): tilted fully towards +t
  Material m;
  m.normal_texture.image = 0;
  m.normal_scale = 1.0f;
  const TangentFrame f = frame_from_normal_tangent({0, 0, 1}, {1, 0, 0, 1});
  const TangentFrame g = shading_frame(m, images, {}, f, true);
  EXPECT_GT(g.n.x, 0.99f);
  EXPECT_NEAR(glm::dot(g.n, g.t), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(glm::cross(g.n, g.t), g.b), 1.0f, 1e-5f); // handedness kept
  // Without a tangent the map cannot be applied and the frame is unchanged.
  EXPECT_EQ(shading_frame(m, images, {}, f, false).n, f.n);
}

} // namespace
} // namespace slf::cook
