// SPDX-License-Identifier: Apache-2.0
// based on: Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces"
// (GGX D, Eq. 33; the specular BRDF, Eq. 20); Heitz 2014, "Understanding the
// Masking-Shadowing Function in Microfacet-Based BRDFs" (height-correlated G2, Eq. 99);
// Heitz 2018, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4); Schlick 1994;
// Ashikhmin & Shirley 2000, "An Anisotropic Phong BRDF Model", Eq. 5; Pharr, Jakob &
// Humphreys, "Physically Based Rendering", 4th ed., Sec. 9.3.6 (conductor Fresnel); the glTF
// 2.0 specification, Appendix B, and KHR_materials_specular / KHR_materials_ior.
#include "slf/cook/trace/bsdf.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <glm/geometric.hpp>

#include "slf/cook/trace/ggx_float.h"

namespace slf::cook {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kInvPi = std::numbers::inv_pi_v<float>;
// Ashikhmin & Shirley 2000, Eq. 5: 28 / (23 pi).
constexpr float kCoupledNorm = 28.0f / (23.0f * kPi);

float max_component(Spectrum v) { return std::max(v.x, std::max(v.y, v.z)); }

bool has_coupled(const Bsdf& b) { return b.coupled_rs < 1.0f && max_component(b.coupled) > 0.0f; }
bool is_rough(const Bsdf& b) { return b.fresnel != Bsdf::Fresnel::none && !b.mirror; }

// Lobe selection probabilities at wo: the luminance of each lobe's rough albedo.
struct LobeChoice {
  float diffuse = 0.0f;
  float specular = 0.0f;
};

LobeChoice choose_lobes(const Bsdf& b, float cos_o) {
  const float d = luminance(b.lambert) + luminance(b.coupled) * (1.0f - b.coupled_rs);
  const float s = b.fresnel == Bsdf::Fresnel::none ? 0.0f : luminance(b.specular_fresnel(cos_o));
  const float sum = d + s;
  if (!(sum > 0.0f)) return {};
  return {d / sum, s / sum};
}

// The per-wo terms of eval (not the lobe choice).
BsdfOutgoing wo_terms(const Bsdf& b, glm::vec3 wo) {
  BsdfOutgoing o;
  o.wo = wo;
  o.valid = wo.z > 0.0f;
  if (!o.valid) return o;
  if (has_coupled(b)) o.falloff_o = ggxf::diffuse_falloff(wo.z);
  if (is_rough(b)) o.l_o = ggxf::stretched_length(wo, b.alpha * b.alpha);
  return o;
}

// f (when F) and the sampling density (when P, into *pdf) of one (wo, wi) pair: the GGX half
// vector and D(h) computed once for both (ggxf::specular_terms). eval, pdf and eval_pdf all
// run this, so their results are bit-identical to each other.
template <bool F, bool P> Spectrum eval_pdf_at(const Bsdf& b, const BsdfOutgoing& o, glm::vec3 wi, float* pdf) {
  if constexpr (P) *pdf = 0.0f;
  if (!o.valid || !(wi.z > 0.0f)) return Spectrum(0.0f);
  Spectrum f(0.0f);
  if constexpr (F) {
    f = b.lambert * kInvPi;
    if (has_coupled(b))
      f += b.coupled * (kCoupledNorm * (1.0f - b.coupled_rs) * (ggxf::diffuse_falloff(wi.z) * o.falloff_o));
  }
  if constexpr (P) *pdf = o.p_diffuse * wi.z * kInvPi;
  if (!is_rough(b)) return f;
  if (!F && !(o.pdf_k > 0.0f)) return f;
  const ggxf::SpecularTerms st = ggxf::specular_terms(o.wo, o.l_o, wi, b.alpha * b.alpha);
  if constexpr (F) f += b.specular_fresnel(st.cos_d) * st.f;
  if constexpr (P) *pdf += o.pdf_k * st.d;
  return f;
}

glm::vec3 cosine_hemisphere(glm::vec2 u) {
  const float r = std::sqrt(u.x);
  const float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u.x))};
}

} // namespace

float luminance(Spectrum rgb) { return 0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z; }

float dielectric_f0(float ior) {
  if (ior == 0.0f) return 1.0f;
  const float r = (ior - 1.0f) / (ior + 1.0f);
  return r * r;
}

Spectrum fresnel_schlick(Spectrum f0, float f90, float cos_d) {
  const float c = 1.0f - std::clamp(cos_d, 0.0f, 1.0f);
  const float c2 = c * c;
  return f0 + (Spectrum(f90) - f0) * (c2 * c2 * c);
}

Spectrum fresnel_conductor(float cos_i, Spectrum eta, Spectrum k) {
  // PBRT 4th ed., FrComplex: Snell's law with a complex index gives a complex cos(theta_t);
  // the reflectance is the mean of |r_parallel|^2 and |r_perpendicular|^2.
  using C = std::complex<double>;
  const double c = std::clamp(static_cast<double>(cos_i), 0.0, 1.0);
  const double sin2_i = 1.0 - c * c;
  Spectrum out(0.0f);
  for (int ch = 0; ch < 3; ++ch) {
    const C n(eta[ch], k[ch]);
    const C sin2_t = sin2_i / (n * n);
    const C cos_t = std::sqrt(1.0 - sin2_t);
    const C r_parl = (n * c - cos_t) / (n * c + cos_t);
    const C r_perp = (c - n * cos_t) / (c + n * cos_t);
    out[ch] = static_cast<float>(0.5 * (std::norm(r_parl) + std::norm(r_perp)));
  }
  return out;
}

Spectrum Bsdf::specular_fresnel(float cos_d) const {
  switch (fresnel) {
  case Fresnel::schlick: return fresnel_schlick(f0, f90, cos_d);
  case Fresnel::conductor: return fresnel_conductor(cos_d, eta, k);
  case Fresnel::none: break;
  }
  return Spectrum(0.0f);
}

glm::vec2 Bsdf::lobe_probabilities(float cos_o) const {
  const LobeChoice p = choose_lobes(*this, cos_o);
  return {p.diffuse, p.specular};
}

bool Bsdf::has_smooth() const {
  return max_component(lambert) > 0.0f || max_component(coupled) * (1.0f - coupled_rs) > 0.0f ||
         (fresnel != Fresnel::none && !mirror);
}

BsdfOutgoing Bsdf::outgoing(glm::vec3 wo) const {
  BsdfOutgoing o = wo_terms(*this, wo);
  if (!o.valid) return o;
  const LobeChoice p = choose_lobes(*this, wo.z);
  o.p_diffuse = p.diffuse;
  o.p_specular = p.specular;
  // G1(wo) = 2 wo.z / (wo.z + l_o), so p_s G1 / (4 wo.z) = p_s / (2 (wo.z + l_o)).
  if (is_rough(*this) && p.specular > 0.0f) o.pdf_k = p.specular / (2.0f * (wo.z + o.l_o));
  return o;
}

Spectrum Bsdf::eval(glm::vec3 wo, glm::vec3 wi) const {
  return eval_pdf_at<true, false>(*this, wo_terms(*this, wo), wi, nullptr);
}

float Bsdf::pdf(glm::vec3 wo, glm::vec3 wi) const {
  float p = 0.0f;
  eval_pdf_at<false, true>(*this, outgoing(wo), wi, &p);
  return p;
}

Spectrum Bsdf::eval_pdf(glm::vec3 wo, glm::vec3 wi, float& pdf_out) const {
  return eval_pdf(outgoing(wo), wi, pdf_out);
}

Spectrum Bsdf::eval_pdf(const BsdfOutgoing& o, glm::vec3 wi, float& pdf_out) const {
  return eval_pdf_at<true, true>(*this, o, wi, &pdf_out);
}

std::optional<BsdfSample> Bsdf::sample(glm::vec3 wo, glm::vec2 u, float u_lobe) const {
  return sample(outgoing(wo), u, u_lobe);
}

std::optional<BsdfSample> Bsdf::sample(const BsdfOutgoing& o, glm::vec2 u, float u_lobe) const {
  if (!o.valid) return std::nullopt;
  if (!(o.p_diffuse + o.p_specular > 0.0f)) return std::nullopt;
  const glm::vec3 wo = o.wo;
  BsdfSample s;
  if (u_lobe >= o.p_diffuse) {
    if (mirror) {
      s.wi = {-wo.x, -wo.y, wo.z};
      s.weight = specular_fresnel(wo.z) / o.p_specular;
      s.pdf = o.p_specular;
      s.delta = true;
      return s;
    }
    // Unit up to rounding (the reflection of a unit vector), as a sampled direction needs.
    s.wi = ggxf::reflect_about(wo, ggxf::sample_vndf_unnormalised(wo, alpha, o.l_o, u));
  } else {
    s.wi = cosine_hemisphere(u);
  }
  if (!(s.wi.z > 0.0f)) return std::nullopt;
  const Spectrum f = eval_pdf_at<true, true>(*this, o, s.wi, &s.pdf);
  if (!(s.pdf > 0.0f)) return std::nullopt;
  s.weight = f * (s.wi.z / s.pdf);
  return s;
}

Bsdf lambert_bsdf(Spectrum rho) {
  Bsdf b;
  b.lambert = rho;
  return b;
}

Bsdf conductor_bsdf(Spectrum eta, Spectrum k, float alpha, bool mirror) {
  Bsdf b;
  b.fresnel = Bsdf::Fresnel::conductor;
  b.eta = eta;
  b.k = k;
  b.alpha = std::max(alpha, kMinGgxAlpha);
  b.mirror = mirror;
  return b;
}

Bsdf schlick_bsdf(Spectrum f0, float f90, float alpha, bool mirror) {
  Bsdf b;
  b.fresnel = Bsdf::Fresnel::schlick;
  b.f0 = f0;
  b.f90 = f90;
  b.alpha = std::max(alpha, kMinGgxAlpha);
  b.mirror = mirror;
  return b;
}

Bsdf evaluate_material(const Material& m, const std::vector<Image>& images, const MaterialInputs& in) {
  const auto tex = [&](const TextureRef& ref) {
    return sample(images, ref, in.uv[static_cast<std::size_t>(ref.texcoord == 1 ? 1 : 0)]);
  };
  const glm::vec4 mr = tex(m.metallic_roughness_texture);
  const float roughness = std::clamp(m.roughness_factor * mr.y, 0.0f, 1.0f);
  const float alpha = std::max(roughness * roughness, kMinGgxAlpha);
  if (m.conductor) return conductor_bsdf(m.conductor->eta, m.conductor->k, alpha, m.perfect_specular);

  const Spectrum base =
      glm::clamp(Spectrum(m.base_color_factor * tex(m.base_color_texture) * in.color), 0.0f, 1.0f);
  const float metallic = std::clamp(m.metallic_factor * mr.z, 0.0f, 1.0f);
  const float spec = std::clamp(m.specular_factor * tex(m.specular_texture).w, 0.0f, 1.0f);
  const Spectrum spec_color = m.specular_color_factor * Spectrum(tex(m.specular_color_texture));
  const Spectrum f0_d = glm::clamp(dielectric_f0(m.ior) * spec_color, 0.0f, 1.0f);

  Bsdf b;
  const float dielectric = 1.0f - metallic;
  b.lambert = base * (dielectric * (1.0f - spec));
  b.coupled = base * (dielectric * spec);
  b.coupled_rs = max_component(f0_d);
  b.f0 = f0_d * (dielectric * spec) + base * metallic;
  b.f90 = dielectric * spec + metallic;
  b.fresnel = b.f90 > 0.0f ? Bsdf::Fresnel::schlick : Bsdf::Fresnel::none;
  b.alpha = alpha;
  b.mirror = m.perfect_specular;
  return b;
}

Spectrum emitted_radiance(const Material& m, const std::vector<Image>& images, const MaterialInputs& in) {
  const glm::vec4 e = sample(images, m.emissive_texture,
                             in.uv[static_cast<std::size_t>(m.emissive_texture.texcoord == 1 ? 1 : 0)]);
  return m.emission() * Spectrum(e);
}

TangentFrame shading_frame(const Material& m, const std::vector<Image>& images, const MaterialInputs& in,
                           const TangentFrame& frame, bool has_tangent) {
  if (!m.normal_texture.present() || !has_tangent) return frame;
  const glm::vec4 texel =
      sample(images, m.normal_texture, in.uv[static_cast<std::size_t>(m.normal_texture.texcoord == 1 ? 1 : 0)]);
  glm::vec3 local = glm::vec3(texel) * 2.0f - 1.0f;
  local.x *= m.normal_scale;
  local.y *= m.normal_scale;
  const glm::vec3 n = frame.to_world(local);
  if (!(glm::dot(n, n) > 0.0f) || !(glm::dot(n, frame.n) > 0.0f)) return frame;
  // Keep the handedness of the interpolated frame: b = cross(n, t) * w.
  const float w = glm::dot(glm::cross(frame.n, frame.t), frame.b) < 0.0f ? -1.0f : 1.0f;
  return frame_from_normal_tangent(n, glm::vec4(frame.t, w));
}

} // namespace slf::cook
