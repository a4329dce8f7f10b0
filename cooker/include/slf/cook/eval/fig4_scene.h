// SPDX-License-Identifier: Apache-2.0
// The pieces of the synthetic Figure 4 scene (synthetic_fig4.h) exposed for testing: the
// scene description, the glossy BRDF (a Fresnel-coupled diffuse term plus a GGX microfacet
// specular lobe) and the direct lighting estimators that make_fig4_sphere() runs per sample
// point. Everything works in double precision in a point's tangent frame (z = normal); HRDF
// values are rounded to float only when stored.
//
// based on: Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces"
// (GGX D, Eq. 33; Smith G1, Eq. 34; the reflection Jacobian 1 / (4 |wo.h|), Eq. 14);
// Heitz 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs"
// (Lambda for GGX, Eq. 86; height-correlated G2, Eq. 99); Heitz 2018, "Sampling the GGX
// Distribution of Visible Normals", JCGT 7(4); Schlick 1994 (Fresnel approximation);
// Ashikhmin & Shirley 2000, "An Anisotropic Phong BRDF Model", Eq. 5 (diffuse term coupled to
// a Fresnel specular layer); Veach 1997, PhD thesis, Ch. 9 (multiple importance sampling,
// power heuristic); Cranley & Patterson 1976 (randomly shifted point sets); Kollig & Keller
// 2002, "Efficient Multidimensional Sampling" (padding stratified 2D sets by random pairing).
//
// All functions are pure except those taking an Rng, which draw from it in a fixed order (so a
// seeded Rng gives the same result on every run); only HammersleySet's constructor and
// cell_radiance allocate. Thread safety: any thread may call any function; an Rng must not be
// shared between threads.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "slf/cook/common/random.h"
#include "slf/cook/trace/microfacet.h"
#include "slf/math/tangent_frame.h"

namespace slf::cook::fig4 {

struct SphereLight {
  glm::dvec3 centre{0.0};
  double radius = 0.1;
  glm::dvec3 radiance{0.0}; // emitted linear RGB radiance, uniform over the surface
};

struct GlossyMaterial {
  glm::dvec3 albedo{0.5, 0.35, 0.25}; // diffuse reflectance rho_d (Ashikhmin & Shirley's R_d)
  double alpha = 0.05;                 // GGX roughness (Walter et al. 2007's alpha_g)
  double f0 = 0.04;                    // Schlick's reflectance at normal incidence (R_s)
};

// The unit sphere at the origin sits on the ground plane y = -1. The ground only bounds where
// lights may be: it is not part of the SLF and its indirect light is left out.
inline constexpr double kGroundY = -1.0;

struct Fig4Scene {
  std::array<SphereLight, 3> lights;
  GlossyMaterial material;
};

// The scene at GGX roughness `alpha`: three small coloured sphere lights around and above the
// sphere (warm, cool, white), none of which occludes another from any point of the sphere and
// all of which lie above the ground, so the only occluder is the sphere itself.
Fig4Scene make_fig4_scene(double alpha);

// Largest luminance (BT.709 Y) of any light's emitted radiance: Eq. 5's peak.
double peak_luminance(const Fig4Scene& scene);

// ---- BRDF (tangent frame, z = normal; directions unit and pointing away) -------------------

// D, Lambda, G1, G2, Schlick's Fresnel and the diffuse falloff are the shared microfacet
// math of trace/microfacet.h (the product's bake uses the same functions).
// The specular lobe f_s = D G2 F / (4 wi.z wo.z) (Walter et al. 2007, Eq. 20), F at wi.h; 0
// when either direction is at or below the horizon. Scalar: the specular layer is white.
double specular_brdf(const GlossyMaterial& m, glm::dvec3 wi, glm::dvec3 wo);
// The diffuse term f_d = 28 rho_d (1 - F0) / (23 pi) falloff(wi.z) falloff(wo.z) (Ashikhmin &
// Shirley 2000, Eq. 5): near-Lambertian (rho_d / pi within 10% for both directions above 60
// degrees elevation), reciprocal, and together with f_s it reflects at most all incident
// energy. A plain Lambert term rho_d / pi would not: the GGX layer alone reflects up to ~85%
// at grazing incidence for alpha = 0.005. 0 below the horizon.
glm::dvec3 diffuse_brdf(const GlossyMaterial& m, glm::dvec3 wi, glm::dvec3 wo);
// f_d + f_s in linear RGB.
glm::dvec3 glossy_brdf(const GlossyMaterial& m, glm::dvec3 wi, glm::dvec3 wo);

// ---- sampling --------------------------------------------------------------------------------

// The cone of directions under which a sphere light is seen from a point: every direction in
// it hits the light sphere and no other does, so "hits the light" is dot(w, axis) >= cos_max.
struct LightCone {
  glm::dvec3 axis{0.0, 0.0, 1.0}; // unit, tangent frame
  glm::dvec3 t{1.0, 0.0, 0.0};    // orthonormal basis around axis, for sampling
  glm::dvec3 b{0.0, 1.0, 0.0};
  double cos_max = 1.0;           // cosine of the half angle, sqrt(1 - (r/d)^2)
  double one_minus_cos_max = 0.0; // computed without cancellation for small cones
  double pdf = 0.0;               // uniform cone density 1 / (2 pi (1 - cos_max))
  glm::dvec3 radiance{0.0};
  bool visible = false;           // false if the whole cone is at or below the horizon
};

// The cone of `light` seen from world position `p` with tangent frame `frame`. Requires p
// outside the light sphere.
LightCone light_cone(const SphereLight& light, glm::dvec3 p, const TangentFrame& frame);
// Uniform direction in the cone for u in [0,1)^2 (u.x -> cos theta, u.y -> azimuth).
glm::dvec3 sample_cone(const LightCone& cone, glm::dvec2 u);
bool cone_contains(const LightCone& cone, glm::dvec3 w);

// A microfacet normal drawn from the GGX distribution of normals visible from wo (wo.z > 0),
// for u in [0,1)^2 (Heitz 2018, Listing 1). Its reflection 2 (wo.h) h - wo has the density
// ggx_vndf_pdf (it may point below the horizon).
glm::dvec3 sample_ggx_vndf(glm::dvec3 wo, double alpha, glm::dvec2 u);
// Density over reflected directions wi of sample_ggx_vndf: G1(wo) D(h) / (4 wo.z), h the half
// vector (Heitz 2018, Eq. 17 times the reflection Jacobian); 0 if wo.z <= 0 or wo.h <= 0.
double ggx_vndf_pdf(glm::dvec3 wo, glm::dvec3 wi, double alpha);

// The n-point Hammersley set (i / n, radical inverse of i in base 2), with the azimuth
// 2 pi * (second coordinate) stored as its cosine and sine. The estimators shift each use of it
// by a random offset modulo 1 (Cranley & Patterson 1976): the set stays stratified and every
// point becomes uniform, so the estimates are unbiased; the shift in azimuth is a rotation, so
// no trigonometry runs per sample.
class HammersleySet {
public:
  struct Point {
    double x;       // i / n
    double y;       // radical inverse of i
    double cos_phi; // of 2 pi y
    double sin_phi;
  };
  // Requires n >= 1.
  explicit HammersleySet(int n);
  int size() const { return static_cast<int>(points_.size()); }
  const Point& operator[](int i) const { return points_[static_cast<std::size_t>(i)]; }

private:
  std::vector<Point> points_;
};

// ---- direct lighting estimators -------------------------------------------------------------

// Estimates E = integral over the cone of L_e max(0, wi.z) dwi, the irradiance from the light
// on the point's tangent plane with self-shadowing, by uniform cone sampling of `set`. Draws 2
// numbers from rng; returns 0 without drawing if !cone.visible.
glm::dvec3 light_irradiance(const LightCone& cone, const HammersleySet& set, Rng& rng);
// The same with the diffuse falloff of wi inside the integral:
// integral of L_e falloff(wi.z) max(0, wi.z) dwi. Draws 2 numbers; 0 if !cone.visible.
glm::dvec3 light_diffuse_irradiance(const LightCone& cone, const HammersleySet& set, Rng& rng);

// What the specular estimator needs of an outgoing direction, computed once for all lights.
struct OutgoingDirection {
  glm::dvec3 wo{0.0, 0.0, 1.0};
  double lambda = 0.0;    // smith_lambda(wo.z)
  double g1 = 1.0;        // smith_g1(wo.z)
  double inv_4cos = 0.25; // 1 / (4 wo.z)
  glm::dvec3 vh{0.0, 0.0, 1.0}, t1{1.0, 0.0, 0.0}, t2{0.0, 1.0, 0.0}; // Heitz 2018's frame
};
// Requires wo.z > 0.
OutgoingDirection outgoing_direction(glm::dvec3 wo, double alpha);

// Estimates the specular radiance reflected towards wo from one light,
// integral over the cone of f_s(wi, wo) L_e wi.z dwi, by MIS (power heuristic, Veach 1997,
// Eq. 9.13) of the points of `set` as uniform cone samples and as GGX VNDF samples (of which
// only those that hit the light count). Draws 4 numbers from rng; returns 0 without drawing if
// !cone.visible.
glm::dvec3 light_specular(const GlossyMaterial& m, const LightCone& cone, const OutgoingDirection& wo,
                          const HammersleySet& set, Rng& rng);

// The lighting at one point, prepared once for all its outgoing directions: the lights' cones
// and the diffuse term's part that does not depend on wo (f_d is separable).
struct PointLighting {
  std::array<LightCone, 3> cones;
  // 28 rho_d (1 - F0) / (23 pi) * sum of light_diffuse_irradiance; times falloff(wo.z) it is
  // the diffuse radiance towards wo.
  glm::dvec3 diffuse{0.0};
};

// Uses `diffuse_set` for the diffuse term (it runs once per point, so it can afford many
// more samples than the per-direction specular). Draws 2 numbers per visible light.
PointLighting prepare_point(const Fig4Scene& scene, glm::dvec3 p, const TangentFrame& frame,
                            const HammersleySet& diffuse_set, Rng& rng);
// Diffuse radiance towards wo (linear RGB); 0 if wo.z <= 0.
glm::dvec3 diffuse_radiance(const PointLighting& point, glm::dvec3 wo);
// Outgoing radiance L_o(wo) (linear RGB) at a prepared point: diffuse plus each light's
// specular with `specular_set`; 0 if wo.z <= 0. Draws 4 numbers per visible light.
glm::dvec3 outgoing_radiance(const Fig4Scene& scene, const PointLighting& point, glm::dvec3 wo,
                             const HammersleySet& specular_set, Rng& rng);

// One HRDF cell (xi1, xi2) of an m1 x m2 grid (concentric_map.h), split into strata x strata
// equal-area strata for the outgoing direction.
struct CellSampling {
  int m1 = 1;
  int m2 = 1;
  int xi1 = 0;
  int xi2 = 0;
  int strata = 1;
};

// Estimates the mean of L_o over the cell's solid angle (what an HRDF value is), as one 4D
// integral over (wo in the cell, wi in each light): each stratum takes set.size() outgoing
// directions (the set, shifted into the stratum) and pairs each with one cone and one VNDF
// sample per light (the set again, under other shifts; MIS as in light_specular). The cell is
// where the integrand is peaky at low roughness, so spending the samples on many outgoing
// directions with one light sample each beats a few directions with many: at alpha = 0.005
// this cuts the error about 5x for the same number of BRDF evaluations. Requires
// 0 <= xi < m and strata >= 1. Draws 2 + (n - 1) + 4 * (visible lights) numbers per stratum
// for an n-point set, and none (returning 0) if no light is visible.
glm::dvec3 cell_radiance(const Fig4Scene& scene, const PointLighting& point, const CellSampling& cell,
                         const HammersleySet& set, Rng& rng);

} // namespace slf::cook::fig4
