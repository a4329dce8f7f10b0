// SPDX-License-Identifier: Apache-2.0
// BSDFs of the path-traced bake, in the local shading frame (z = shading normal, directions
// unit and pointing away from the surface), and the evaluation of a Scene::Material at a
// surface point into one of them.
//
// One Bsdf describes every material the importer produces as a sum of up to three terms:
//   f = lambert / pi                                   (Lambert)
//     + f_AS(coupled, coupled_rs)                      (Ashikhmin & Shirley 2000, Eq. 5)
//     + D G2 F / (4 wi.z wo.z)   or a delta mirror F   (Walter et al. 2007, Eq. 20)
// with D the GGX / Trowbridge-Reitz distribution (Walter et al. 2007, Eq. 33), G2 Smith's
// height-correlated masking-shadowing (Heitz 2014, Eq. 99) and F either a Schlick
// approximation with a scalar F90 or the exact Fresnel reflectance of a conductor with a
// complex index of refraction (Pharr, Jakob & Humphreys, PBRT 4th ed., Sec. 9.3.6). The GGX
// D, G1, G2, VNDF sampling and the diffuse falloff are ggx_float.h's single-precision forms,
// tested against microfacet.h's double-precision functions.
//
// How the glTF metallic-roughness model becomes one (docs/bake.md): with base colour c,
// metallic m, KHR_materials_specular weight s and dielectric F0_d = min(F0(ior) * specular
// colour, 1), the material is the convex combination
//   (1 - m) (1 - s) Lambert(c) + (1 - m) s [f_AS(c, max F0_d) + GGX(Schlick F0_d, F90 = 1)]
//   + m GGX(Schlick F0 = c, F90 = 1),
// each member reflecting at most the energy it receives (Ashikhmin & Shirley designed f_AS so
// that it and a Schlick-Fresnel specular layer together do), so the sum does too, it is
// reciprocal, and s = 0 leaves a pure Lambert surface. The specular members share D and G2, so
// their Fresnel terms add into one Schlick term. A Conductor replaces all of this with GGX
// (or the delta mirror) times its complex-IOR Fresnel, without a diffuse term and without the
// base colour. perfect_specular replaces the GGX lobe (not the diffuse terms) by a delta mirror
// with the same Fresnel.
//
// All functions are pure; any thread may call them. Nothing allocates.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "slf/cook/import/scene.h"
#include "slf/math/tangent_frame.h"

namespace slf::cook {

// Linear RGB radiance, irradiance or reflectance.
using Spectrum = glm::vec3;

// BT.709 luminance of linear RGB.
float luminance(Spectrum rgb);

// The smallest GGX alpha a rough lobe uses: glTF allows roughness 0, where D becomes a delta
// that sampling and evaluation in float cannot resolve; perfect_specular is the delta lobe.
inline constexpr float kMinGgxAlpha = 1.0e-3f;

// Reflectance at normal incidence of a dielectric with relative index `ior`: ((ior-1)/(ior+1))^2;
// glTF's ior = 0 means an infinite index, reflectance 1.
float dielectric_f0(float ior);
// Schlick 1994 with a scalar grazing value: f0 + (f90 - f0)(1 - cos)^5, cos clamped to [0, 1].
Spectrum fresnel_schlick(Spectrum f0, float f90, float cos_d);
// Exact Fresnel reflectance (unpolarised) of a conductor with complex index eta + i k per
// channel, from outside at cos(theta_i) = cos_i in [0, 1] (PBRT 4th ed., Eq. 9.6 with the
// complex-valued Snell's law, Sec. 9.3.6). At cos_i = 1 it equals
// ((eta - 1)^2 + k^2) / ((eta + 1)^2 + k^2). Requires eta > 0.
Spectrum fresnel_conductor(float cos_i, Spectrum eta, Spectrum k);

struct BsdfSample {
  glm::vec3 wi{0.0f, 0.0f, 1.0f}; // local frame, unit, wi.z > 0
  // f cos(theta_i) / pdf: what the path throughput is multiplied by. For a delta sample,
  // F / (probability of choosing the mirror lobe).
  Spectrum weight{0.0f};
  // Solid-angle density of sample() at wi (the lobe mixture), or for a delta sample the
  // discrete probability of choosing the mirror lobe.
  float pdf = 0.0f;
  bool delta = false;
};

// What eval / pdf / sample need of one outgoing direction wo (local frame), computed once by
// Bsdf::outgoing() and shared by every evaluation and sample at that wo (a path vertex's light
// sample and BSDF sample): the lobe choice, the GGX Lambda ratio and the diffuse falloff.
struct BsdfOutgoing {
  glm::vec3 wo{0.0f, 0.0f, 1.0f};
  bool valid = false;      // wo.z > 0
  float p_diffuse = 0.0f;  // lobe_probabilities(wo.z)
  float p_specular = 0.0f;
  float l_o = 1.0f;        // ggxf::stretched_length(wo) (rough specular lobe only)
  float pdf_k = 0.0f;      // p_specular G1(wo) / (4 wo.z): the rough lobe's density is pdf_k D(h)
  float falloff_o = 0.0f;  // ggxf::diffuse_falloff(wo.z) (coupled diffuse term only)
};

struct Bsdf {
  enum class Fresnel { none, schlick, conductor };

  Spectrum lambert{0.0f};    // reflectance of the Lambert term
  Spectrum coupled{0.0f};    // rho_d of the Ashikhmin-Shirley diffuse term
  float coupled_rs = 0.0f;   // its R_s (the specular layer's normal reflectance, scalar)

  Fresnel fresnel = Fresnel::none; // None: no specular lobe
  Spectrum f0{0.0f};         // Schlick
  float f90 = 1.0f;          // Schlick
  Spectrum eta{1.0f};        // Conductor
  Spectrum k{0.0f};          // Conductor
  float alpha = 1.0f;        // GGX alpha (>= kMinGgxAlpha), unused by the mirror
  bool mirror = false;       // the specular lobe is a delta mirror

  // The specular lobe's Fresnel at cos(theta_d) (0 if there is none).
  Spectrum specular_fresnel(float cos_d) const;

  // The non-delta part of f(wo, wi); 0 unless both wo.z > 0 and wi.z > 0. Reciprocal.
  Spectrum eval(glm::vec3 wo, glm::vec3 wi) const;
  // Solid-angle density with which sample() returns a non-delta wi (the lobe mixture). 0
  // where eval is 0 by the horizon rule.
  float pdf(glm::vec3 wo, glm::vec3 wi) const;
  // eval(wo, wi), with pdf(wo, wi) stored in `pdf` (the half vector, D and the lobe choice
  // computed once; bit-identical to the two calls).
  Spectrum eval_pdf(glm::vec3 wo, glm::vec3 wi, float& pdf) const;
  // Draws wi for wo (wo.z > 0) from u in [0,1)^2 and u_lobe in [0,1) (lobe choice): cosine
  // hemisphere for the diffuse terms, the GGX distribution of visible normals (Heitz 2018)
  // or the mirror for the specular lobe, chosen with probabilities proportional to the
  // luminance of each lobe's approximate albedo at wo. nullopt if wo.z <= 0, the BSDF is
  // black, or the drawn direction falls below the horizon (the path ends; the mass lost there
  // is part of what pdf() leaves out, so estimates stay unbiased).
  std::optional<BsdfSample> sample(glm::vec3 wo, glm::vec2 u, float u_lobe) const;

  // The per-wo terms for the three calls below, which are bit-identical to eval_pdf(wo, ...)
  // and sample(wo, ...) (those call them).
  BsdfOutgoing outgoing(glm::vec3 wo) const;
  Spectrum eval_pdf(const BsdfOutgoing& o, glm::vec3 wi, float& pdf) const;
  std::optional<BsdfSample> sample(const BsdfOutgoing& o, glm::vec2 u, float u_lobe) const;

  // The probabilities with which sample() picks the diffuse terms (x) and the specular lobe
  // (y) at cos(theta_o) = wo.z > 0: pdf(wo, wi) = x wi.z / pi + y * (the GGX VNDF density,
  // Heitz 2018, G1(wo) D(h) / (4 wo.z)) for a rough lobe; for a mirror y is the probability
  // of the delta sample. (0, 0) for a black BSDF.
  glm::vec2 lobe_probabilities(float cos_o) const;

  bool has_delta() const { return mirror && fresnel != Fresnel::none; }
  // True when the BSDF has a non-delta part (next-event estimation is useful).
  bool has_smooth() const;
};

// Builders of the single terms, for tests and for scenes made in code.
Bsdf lambert_bsdf(Spectrum rho);
Bsdf conductor_bsdf(Spectrum eta, Spectrum k, float alpha, bool mirror);
Bsdf schlick_bsdf(Spectrum f0, float f90, float alpha, bool mirror); // specular lobe only

// Per-point inputs of material evaluation (interpolated vertex data of a hit).
struct MaterialInputs {
  std::array<glm::vec2, 2> uv{glm::vec2(0.0f), glm::vec2(0.0f)}; // TEXCOORD_0, TEXCOORD_1
  glm::vec4 color{1.0f};     // COLOR_0 (multiplies the base colour, as glTF specifies)
};

// The material at a point. Texture lookups use slf::cook::sample (scene.h): base colour
// (times COLOR_0), metallic-roughness (G = roughness, B = metallic), specular (A) and specular
// colour (RGB). alpha = max(roughness^2, kMinGgxAlpha). Alpha modes (mask, blend) are not
// applied: every surface is opaque. Precondition: the material's texture references index
// `images`.
Bsdf evaluate_material(const Material& material, const std::vector<Image>& images, const MaterialInputs& in);

// Emitted radiance of the material's front side: emission() times the emissive texture.
Spectrum emitted_radiance(const Material& material, const std::vector<Image>& images, const MaterialInputs& in);

// The shading frame at a point: `frame` (built from the interpolated normal and tangent)
// tilted by the material's normal map when it has one and the frame came from a tangent
// (normal_scale scales the map's x and y, glTF 2.0 Sec. 3.9.3); unchanged otherwise.
TangentFrame shading_frame(const Material& material, const std::vector<Image>& images, const MaterialInputs& in,
                           const TangentFrame& frame, bool has_tangent);

} // namespace slf::cook
