// SPDX-License-Identifier: Apache-2.0
// Single-precision GGX functions for the path tracer's per-vertex work: the same quantities as
// microfacet.h's double-precision functions (ggx_d, smith_lambda / smith_g1 / smith_g2,
// diffuse_falloff) and the Figure 4 reference sampler (fig4::sample_ggx_vndf, ggx_vndf_pdf),
// written in forms that keep float accurate down to kMinGgxAlpha (tested against the double
// ones over a grid of angles and roughnesses, tests/cooker/trace/ggx_float_test.cpp):
//
// - D from the unnormalised half vector t = wi + wo: D = a^2 |t|^4 / (pi (tx^2 + ty^2 + a^2 tz^2)^2)
//   (sin^2 theta_h = (tx^2 + ty^2) / |t|^2: no 1 - cos^2 cancellation near the peak, no square
//   root; Walter et al. 2007, Eq. 33).
// - Smith's Lambda through r(w) = sqrt(wz^2 + a^2 (wx^2 + wy^2)) / wz = sqrt(1 + a^2 tan^2), so
//   Lambda = (r - 1) / 2 (Heitz 2014, Eq. 86), G1 = 2 / (1 + r) and the height-correlated
//   G2 = 1 / (1 + Lambda_i + Lambda_o) = 2 / (r_i + r_o) (Heitz 2014, Eq. 99), all without
//   cancellation; the length in r is also the stretched direction of Heitz 2018's sampler.
// - The visible-normal sampler of Heitz 2018 (JCGT 7(4), Listing 1), u.x -> radius, u.y ->
//   azimuth as in fig4::sample_ggx_vndf.
//
// Pure inline functions; nothing allocates; any thread may call them.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace slf::cook::ggxf {

inline constexpr float kPi = std::numbers::pi_v<float>;
inline constexpr float kInvPi = std::numbers::inv_pi_v<float>;

// GGX D(h) for the unnormalised half vector t (h = t / |t|), a2 = alpha^2; 0 for tz <= 0.
inline float d(glm::vec3 t, float a2) {
  if (!(t.z > 0.0f)) return 0.0f;
  const float s2 = t.x * t.x + t.y * t.y;
  const float len2 = s2 + t.z * t.z;
  const float den = s2 + a2 * t.z * t.z;
  return den > 0.0f ? a2 * len2 * len2 * kInvPi / (den * den) : 0.0f;
}

// sqrt(1 + alpha^2 tan^2 theta) of a direction w with w.z > 0 (any length): 1 + 2 Lambda(w).
inline float lambda_ratio(glm::vec3 w, float a2) {
  return std::sqrt(w.z * w.z + a2 * (w.x * w.x + w.y * w.y)) / w.z;
}
// Smith's Lambda, G1 and the height-correlated G2 from lambda_ratio values.
inline float lambda(float r) { return 0.5f * (r - 1.0f); }
inline float g1(float r) { return 2.0f / (1.0f + r); }
inline float g2(float r_i, float r_o) { return 2.0f / (r_i + r_o); }

// Ashikhmin & Shirley's diffuse falloff 1 - (1 - cos/2)^5, cos clamped to [0, 1].
inline float diffuse_falloff(float cos_t) {
  const float c = 1.0f - 0.5f * std::clamp(cos_t, 0.0f, 1.0f);
  const float c2 = c * c;
  return 1.0f - c2 * c2 * c;
}

// sqrt(wz^2 + a^2 (wx^2 + wy^2)) = wz lambda_ratio(w): the length of Heitz 2018's stretched
// direction (alpha wx, alpha wy, wz).
inline float stretched_length(glm::vec3 w, float a2) { return std::sqrt(w.z * w.z + a2 * (w.x * w.x + w.y * w.y)); }

// The rough specular term's factors for unit wo, wi above the horizon, with l_o =
// stretched_length(wo): with t = wo + wi, S = l_i wo.z + l_o wi.z (so G2 = 2 wi.z wo.z / S),
//   f = D G2 / (4 wi.z wo.z) = D / (2 S)   (the BRDF without its Fresnel factor),
//   d = D(h),
//   cos_d = wi.h = |t| / 2                  (the Fresnel angle),
// computed with one division and two square roots.
struct SpecularTerms {
  float f = 0.0f;
  float d = 0.0f;
  float cos_d = 1.0f;
};
inline SpecularTerms specular_terms(glm::vec3 wo, float l_o, glm::vec3 wi, float a2) {
  const glm::vec3 t = wo + wi;
  const float s2 = t.x * t.x + t.y * t.y;
  const float len2 = s2 + t.z * t.z;
  const float den = s2 + a2 * t.z * t.z;
  SpecularTerms out;
  out.cos_d = 0.5f * std::sqrt(len2);
  if (!(t.z > 0.0f) || !(den > 0.0f)) return out;
  const float two_s = 2.0f * (stretched_length(wi, a2) * wo.z + l_o * wi.z);
  const float num = a2 * len2 * len2;
  out.f = num / (kPi * den * den * two_s);
  out.d = out.f * two_s;
  return out;
}

// A microfacet normal drawn from the GGX distribution of normals visible from wo (unit, wo.z
// > 0) for u in [0,1)^2 (Heitz 2018, Listing 1), l_o = stretched_length(wo); not normalised
// (its direction is the sample: the reflection of wo about it is reflect_about()).
inline glm::vec3 sample_vndf_unnormalised(glm::vec3 wo, float alpha, float l_o, glm::vec2 u) {
  const float sin2 = wo.x * wo.x + wo.y * wo.y;
  const float inv_len = 1.0f / l_o;
  const glm::vec3 vh(alpha * wo.x * inv_len, alpha * wo.y * inv_len, wo.z * inv_len);
  glm::vec3 t1(1.0f, 0.0f, 0.0f);
  if (sin2 > 0.0f) {
    const float inv = 1.0f / std::sqrt(sin2);
    t1 = glm::vec3(-wo.y * inv, wo.x * inv, 0.0f);
  }
  const glm::vec3 t2 = glm::cross(vh, t1);
  const float r = std::sqrt(u.x);
  const float phi = 2.0f * kPi * u.y;
  const float cos_phi = std::cos(phi), sin_phi = std::sin(phi);
  const float p1 = r * cos_phi;
  const float a = r * sin_phi;
  // Listing 1's s = (1 + vh.z) / 2, with 1 - s = a^2 sin^2 / (2 l (l + wo.z)) free of the
  // 1 - vh.z cancellation.
  const float one_minus_s = 0.5f * alpha * alpha * sin2 / (l_o * (l_o + wo.z));
  const float s = 1.0f - one_minus_s;
  // q = sqrt(1 - p1^2) and the normal's component along vh, sqrt(1 - p1^2 - p2^2), written
  // without cancellation (in float the direct forms lose up to half their digits in the
  // distribution's tail, u.x -> 1): 1 - p1^2 = (1 - u.x) + u.x sin^2, q^2 - a^2 = 1 - u.x, and
  // 1 - p1^2 - p2^2 = (q - p2)(q + p2) = s (q - a) (s (q + a) + 2 (1 - s) q).
  const float omu = 1.0f - u.x;
  const float q = std::sqrt(omu + u.x * sin_phi * sin_phi);
  float q_minus = q - a, q_plus = q + a;
  if (a >= 0.0f)
    q_minus = q_plus > 0.0f ? omu / q_plus : 0.0f;
  else
    q_plus = q_minus > 0.0f ? omu / q_minus : 0.0f;
  const float p2 = one_minus_s * q + s * a;
  const float along = std::sqrt(std::max(0.0f, s * q_minus * (s * q_plus + 2.0f * one_minus_s * q)));
  const glm::vec3 nh = p1 * t1 + p2 * t2 + along * vh;
  return {alpha * nh.x, alpha * nh.y, std::max(0.0f, nh.z)};
}
// The unit microfacet normal (fig4::sample_ggx_vndf's).
inline glm::vec3 sample_vndf(glm::vec3 wo, float alpha, glm::vec2 u) {
  return glm::normalize(sample_vndf_unnormalised(wo, alpha, stretched_length(wo, alpha * alpha), u));
}
// 2 (wo.h) h - wo for h = m / |m| (one division, no square root).
inline glm::vec3 reflect_about(glm::vec3 wo, glm::vec3 m) { return (2.0f * glm::dot(wo, m) / glm::dot(m, m)) * m - wo; }

// Density over reflected directions wi of sample_vndf: G1(wo) D(h) / (4 wo.z), with r_o =
// lambda_ratio(wo); 0 if wo.h <= 0 (wo, wi unit, wo.z > 0).
inline float vndf_pdf(glm::vec3 wo, float r_o, glm::vec3 wi, float a2) {
  const glm::vec3 t = wi + wo;
  if (!(glm::dot(wo, t) > 0.0f)) return 0.0f;
  return g1(r_o) * d(t, a2) / (4.0f * wo.z);
}

} // namespace slf::cook::ggxf
