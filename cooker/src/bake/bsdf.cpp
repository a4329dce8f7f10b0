// based on: Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces"
// (GGX D, Eq. 33; the specular BRDF, Eq. 20); Heitz 2014, "Understanding the
// Masking-Shadowing Function in Microfacet-Based BRDFs" (height-correlated G2, Eq. 99);
// Heitz 2018, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4); Schlick 1994;
// Ashikhmin & Shirley 2000, "An Anisotropic Phong BRDF Model", Eq. 5; Pharr, Jakob &
// Humphreys, "Physically Based Rendering", 4th ed., Sec. 9.3.6 (conductor Fresnel); the glTF
// 2.0 specification, Appendix B, and KHR_materials_specular / KHR_materials_ior.
#include "slf/cook/bake/bsdf.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <glm/geometric.hpp>

#include "slf/cook/fig4_scene.h"

namespace slf::cook {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kInvPi = std::numbers::inv_pi_v<float>;
// Ashikhmin & Shirley 2000, Eq. 5: 28 / (23 pi).
constexpr float kCoupledNorm = 28.0f / (23.0f * kPi);

float max_component(Spectrum v) { return std::max(v.x, std::max(v.y, v.z)); }

glm::dvec3 to_d(glm::vec3 v) { return glm::dvec3(v); }

// Lobe selection probabilities at wo: the luminance of each lobe's rough albedo.
struct LobeChoice {
  float diffuse = 0.0f;
  float specular = 0.0f;
};

LobeChoice choose_lobes(const Bsdf& b, float cos_o) {
  const float d = luminance(b.lambert) + luminance(b.coupled) * (1.0f - b.coupled_rs);
  const float s = b.fresnel == Bsdf::Fresnel::None ? 0.0f : luminance(b.specular_fresnel(cos_o));
  const float sum = d + s;
  if (!(sum > 0.0f)) return {};
  return {d / sum, s / sum};
}

// The GGX specular term D G2 F / (4 wi.z wo.z), in double for the small-alpha peak.
Spectrum ggx_eval(const Bsdf& b, glm::vec3 wo, glm::vec3 wi) {
  const glm::dvec3 o = to_d(wo), i = to_d(wi);
  const glm::dvec3 sum = o + i;
  const double len = glm::length(sum);
  if (!(len > 0.0)) return Spectrum(0.0f);
  const glm::dvec3 h = sum / len;
  const double d = fig4::ggx_d(h.z, b.alpha);
  const double g = fig4::smith_g2(i.z, o.z, b.alpha);
  const double scale = d * g / (4.0 * i.z * o.z);
  return b.specular_fresnel(static_cast<float>(glm::dot(i, h))) * static_cast<float>(scale);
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
  case Fresnel::Schlick: return fresnel_schlick(f0, f90, cos_d);
  case Fresnel::Conductor: return fresnel_conductor(cos_d, eta, k);
  case Fresnel::None: break;
  }
  return Spectrum(0.0f);
}

glm::vec2 Bsdf::lobe_probabilities(float cos_o) const {
  const LobeChoice p = choose_lobes(*this, cos_o);
  return {p.diffuse, p.specular};
}

bool Bsdf::has_smooth() const {
  return max_component(lambert) > 0.0f || max_component(coupled) * (1.0f - coupled_rs) > 0.0f ||
         (fresnel != Fresnel::None && !mirror);
}

namespace {

// eval and pdf of one (wo, wi) pair with the lobe choice at wo given: the GGX half vector and
// D(h) are computed once for both. The arithmetic is eval's and pdf's own, operation for
// operation (ggx_eval; fig4::ggx_vndf_pdf = G1(wo) D(h) / (4 wo.z) for wo.h > 0), so the
// results are bit-identical to calling them separately.
Spectrum eval_pdf_at(const Bsdf& b, const LobeChoice& p, glm::vec3 wo, glm::vec3 wi, float& pdf) {
  pdf = 0.0f;
  if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return Spectrum(0.0f);
  Spectrum f = b.lambert * kInvPi;
  if (b.coupled_rs < 1.0f && max_component(b.coupled) > 0.0f) {
    const double fall = fig4::diffuse_falloff(wi.z) * fig4::diffuse_falloff(wo.z);
    f += b.coupled * (kCoupledNorm * (1.0f - b.coupled_rs) * static_cast<float>(fall));
  }
  pdf = p.diffuse * wi.z * kInvPi;
  const bool rough = b.fresnel != Bsdf::Fresnel::None && !b.mirror;
  const bool spec_pdf = p.specular > 0.0f && !b.mirror;
  if (!rough && !spec_pdf) return f;
  const glm::dvec3 o = to_d(wo), i = to_d(wi);
  const glm::dvec3 sum = i + o; // ggx_vndf_pdf adds wi + wo; ggx_eval wo + wi: the same sum
  const double len = glm::length(sum);
  if (!(len > 0.0)) return f;
  const glm::dvec3 h = sum / len;
  const double d = fig4::ggx_d(h.z, b.alpha);
  if (rough) {
    const double g = fig4::smith_g2(i.z, o.z, b.alpha);
    const double scale = d * g / (4.0 * i.z * o.z);
    f += b.specular_fresnel(static_cast<float>(glm::dot(i, h))) * static_cast<float>(scale);
  }
  if (spec_pdf && glm::dot(o, h) > 0.0)
    pdf += p.specular * static_cast<float>(fig4::smith_g1(o.z, b.alpha) * d / (4.0 * o.z));
  return f;
}

} // namespace

Spectrum Bsdf::eval(glm::vec3 wo, glm::vec3 wi) const {
  if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return Spectrum(0.0f);
  Spectrum f = lambert * kInvPi;
  if (coupled_rs < 1.0f && max_component(coupled) > 0.0f) {
    const double fall = fig4::diffuse_falloff(wi.z) * fig4::diffuse_falloff(wo.z);
    f += coupled * (kCoupledNorm * (1.0f - coupled_rs) * static_cast<float>(fall));
  }
  if (fresnel != Fresnel::None && !mirror) f += ggx_eval(*this, wo, wi);
  return f;
}

float Bsdf::pdf(glm::vec3 wo, glm::vec3 wi) const {
  if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
  const LobeChoice p = choose_lobes(*this, wo.z);
  float pdf = p.diffuse * wi.z * kInvPi;
  if (p.specular > 0.0f && !mirror)
    pdf += p.specular * static_cast<float>(fig4::ggx_vndf_pdf(to_d(wo), to_d(wi), alpha));
  return pdf;
}

Spectrum Bsdf::eval_pdf(glm::vec3 wo, glm::vec3 wi, float& pdf_out) const {
  if (!(wo.z > 0.0f) || !(wi.z > 0.0f)) {
    pdf_out = 0.0f;
    return Spectrum(0.0f);
  }
  return eval_pdf_at(*this, choose_lobes(*this, wo.z), wo, wi, pdf_out);
}

std::optional<BsdfSample> Bsdf::sample(glm::vec3 wo, glm::vec2 u, float u_lobe) const {
  if (!(wo.z > 0.0f)) return std::nullopt;
  const LobeChoice p = choose_lobes(*this, wo.z);
  if (!(p.diffuse + p.specular > 0.0f)) return std::nullopt;
  BsdfSample s;
  if (u_lobe >= p.diffuse) {
    if (mirror) {
      s.wi = {-wo.x, -wo.y, wo.z};
      s.weight = specular_fresnel(wo.z) / p.specular;
      s.pdf = p.specular;
      s.delta = true;
      return s;
    }
    const glm::dvec3 h = fig4::sample_ggx_vndf(to_d(wo), alpha, glm::dvec2(u));
    const glm::dvec3 o = to_d(wo);
    s.wi = glm::vec3(glm::normalize(2.0 * glm::dot(o, h) * h - o));
  } else {
    s.wi = cosine_hemisphere(u);
  }
  if (!(s.wi.z > 0.0f)) return std::nullopt;
  const Spectrum f = eval_pdf_at(*this, p, wo, s.wi, s.pdf);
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
  b.fresnel = Bsdf::Fresnel::Conductor;
  b.eta = eta;
  b.k = k;
  b.alpha = std::max(alpha, kMinGgxAlpha);
  b.mirror = mirror;
  return b;
}

Bsdf schlick_bsdf(Spectrum f0, float f90, float alpha, bool mirror) {
  Bsdf b;
  b.fresnel = Bsdf::Fresnel::Schlick;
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
  b.fresnel = b.f90 > 0.0f ? Bsdf::Fresnel::Schlick : Bsdf::Fresnel::None;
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
