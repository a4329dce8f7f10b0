// SPDX-License-Identifier: Apache-2.0
// The single-precision GGX functions of the path tracer (bake/ggx_float.h) against the
// double-precision reference functions of fig4_scene.h, over a grid of directions (elevations
// from the normal to 0.01 degrees above the horizon, several azimuths) and roughnesses from
// kMinGgxAlpha to 1. Inputs are the same float vectors for both sides, so the differences are
// the float arithmetic's alone.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "slf/cook/trace/bsdf.h"
#include "slf/cook/trace/ggx_float.h"
#include "slf/cook/eval/fig4_scene.h"

namespace slf::cook {
namespace {

const std::vector<double> kAlphas{1e-3, 3e-3, 0.01, 0.05, 0.2, 0.5, 1.0};

// Unit float directions: elevations in degrees above the horizon, several azimuths.
std::vector<glm::vec3> directions() {
  std::vector<glm::vec3> out;
  for (double elev : {90.0, 89.99, 89.9, 89.0, 85.0, 75.0, 60.0, 45.0, 30.0, 15.0, 5.0, 1.0, 0.1, 0.01})
    for (double az : {0.0, 0.7, 2.1, 3.3, 4.9}) {
      const double th = (90.0 - elev) * std::numbers::pi / 180.0;
      out.push_back(glm::normalize(
          glm::vec3(glm::dvec3(std::sin(th) * std::cos(az), std::sin(th) * std::sin(az), std::cos(th)))));
    }
  return out;
}

double rel(double got, double want) { return std::abs(got - want) / std::max(std::abs(want), 1e-300); }

TEST(BakeGgxFloat, DistributionAndMaskingMatchTheDoubleReference) {
  const std::vector<glm::vec3> dirs = directions();
  double worst_d = 0.0, worst_g1 = 0.0, worst_g2 = 0.0, worst_f = 0.0, worst_cos = 0.0, worst_pdf = 0.0;
  for (double alpha : kAlphas) {
    const float a = static_cast<float>(alpha), a2 = a * a;
    for (const glm::vec3& wo : dirs) {
      const glm::dvec3 o(wo);
      const float r_o = ggxf::lambda_ratio(wo, a2);
      worst_g1 = std::max(worst_g1, rel(ggxf::g1(r_o), smith_g1(o.z, alpha)));
      const float l_o = ggxf::stretched_length(wo, a2);
      for (const glm::vec3& wi : dirs) {
        const glm::dvec3 i(wi);
        // D of the float half vector, in double.
        const glm::vec3 t = wo + wi;
        const glm::dvec3 td(t);
        const double d_ref = ggx_d(td.z / glm::length(td), alpha);
        worst_d = std::max(worst_d, rel(ggxf::d(t, a2), d_ref));
        const double g2_ref = smith_g2(i.z, o.z, alpha);
        worst_g2 = std::max(worst_g2, rel(ggxf::g2(ggxf::lambda_ratio(wi, a2), r_o), g2_ref));
        const ggxf::SpecularTerms st = ggxf::specular_terms(wo, l_o, wi, a2);
        const glm::dvec3 h = glm::normalize(o + i);
        worst_f = std::max(worst_f, rel(st.f, d_ref * g2_ref / (4.0 * i.z * o.z)));
        worst_d = std::max(worst_d, rel(st.d, d_ref));
        worst_cos = std::max(worst_cos, std::abs(st.cos_d - glm::dot(i, h)));
        worst_pdf = std::max(worst_pdf, rel(ggxf::vndf_pdf(wo, r_o, wi, a2), fig4::ggx_vndf_pdf(o, i, alpha)));
      }
    }
  }
  // Measured: D, f, pdf 5-7e-7 relative, G1 and G2 2.4e-7 (a few float roundings), cos_d
  // 6.5e-7 absolute.
  EXPECT_LT(worst_d, 2e-6);
  EXPECT_LT(worst_g1, 1e-6);
  EXPECT_LT(worst_g2, 1e-6);
  EXPECT_LT(worst_f, 2e-6);
  EXPECT_LT(worst_cos, 2e-6);
  EXPECT_LT(worst_pdf, 2e-6);
  std::printf("float vs double, worst relative: D %.2g G1 %.2g G2 %.2g f %.2g pdf %.2g; cos_d absolute %.2g\n", worst_d,
              worst_g1, worst_g2, worst_f, worst_pdf, worst_cos);
}

TEST(BakeGgxFloat, VisibleNormalSamplesMatchTheDoubleReference) {
  const std::vector<glm::vec3> dirs = directions();
  double worst_h = 0.0, worst_wi = 0.0;
  for (double alpha : kAlphas) {
    const float a = static_cast<float>(alpha);
    for (const glm::vec3& wo : dirs) {
      // (every direction of the grid, 0.01 degrees above the horizon included)
      for (float ux : {0.0f, 0.01f, 0.3f, 0.5f, 0.8f, 0.99f, 0.9999f})
        for (float uy : {0.0f, 0.1f, 0.37f, 0.5f, 0.75f, 0.93f}) {
          const glm::vec2 u(ux, uy);
          const glm::dvec3 h_ref = fig4::sample_ggx_vndf(glm::dvec3(wo), alpha, glm::dvec2(u));
          const glm::vec3 h = ggxf::sample_vndf(wo, a, u);
          // The error relative to the sample's own tilt from the normal (plus alpha): the map's
          // tail (u.x -> 1) tilts by up to 100 alpha.
          const double scale = std::min(alpha, 1.0) + std::sqrt(h_ref.x * h_ref.x + h_ref.y * h_ref.y);
          const double eh = glm::length(glm::dvec3(h) - h_ref) / scale;
          worst_h = std::max(worst_h, eh);
          const glm::dvec3 o(wo);
          const glm::dvec3 wi_ref = 2.0 * glm::dot(o, h_ref) * h_ref - o;
          const glm::vec3 m = ggxf::sample_vndf_unnormalised(wo, a, ggxf::stretched_length(wo, a * a), u);
          worst_wi = std::max(worst_wi, glm::length(glm::dvec3(ggxf::reflect_about(wo, m)) - wi_ref) / scale);
        }
    }
  }
  EXPECT_LT(worst_h, 2e-4); // measured 1.1e-4 (0.01 degrees above the horizon)
  EXPECT_LT(worst_wi, 5e-4); // measured 2.3e-4 (grazing wo)
  std::printf("float vs double VNDF samples, worst error / (alpha + tilt): h %.2g, reflected %.2g\n", worst_h, worst_wi);
}

TEST(BakeGgxFloat, DiffuseFalloffMatchesTheDoubleReference) {
  for (int i = -2; i <= 1002; ++i) {
    const float c = static_cast<float>(i) / 1000.0f;
    EXPECT_NEAR(ggxf::diffuse_falloff(c), diffuse_falloff(c), 2e-7) << c;
  }
}

// The Bsdf's rough specular lobe (f and pdf) against the same lobe in double from fig4_scene.h.
TEST(BakeGgxFloat, BsdfSpecularLobeMatchesTheDoubleReference) {
  const std::vector<glm::vec3> dirs = directions();
  double worst_f = 0.0, worst_pdf = 0.0;
  for (double alpha : kAlphas) {
    const Bsdf b = schlick_bsdf(Spectrum(0.04f, 0.5f, 1.0f), 1.0f, static_cast<float>(alpha), false);
    for (const glm::vec3& wo : dirs)
      for (const glm::vec3& wi : dirs) {
        const glm::dvec3 o(wo), i(wi);
        const glm::dvec3 h = glm::normalize(o + i);
        const double dg = ggx_d(h.z, alpha) * smith_g2(i.z, o.z, alpha) / (4.0 * i.z * o.z);
        float pdf = 0.0f;
        const Spectrum f = b.eval_pdf(wo, wi, pdf);
        for (int c = 0; c < 3; ++c) {
          const double want = dg * fresnel_schlick(b.f0[c], glm::dot(i, h));
          worst_f = std::max(worst_f, rel(f[c], want));
        }
        worst_pdf = std::max(worst_pdf, rel(pdf, fig4::ggx_vndf_pdf(o, i, alpha))); // one lobe: p_s = 1
      }
  }
  EXPECT_LT(worst_f, 1e-5); // measured 3.5e-6: Schlick's (1 - cos)^5 at grazing cos_d amplifies rounding
  EXPECT_LT(worst_pdf, 2e-6);
  std::printf("Bsdf float vs double, worst relative: f %.2g pdf %.2g\n", worst_f, worst_pdf);
}

} // namespace
} // namespace slf::cook
