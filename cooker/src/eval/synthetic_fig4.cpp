// SPDX-License-Identifier: Apache-2.0
// The paper's Figure 4 scene as direct-lighting HRDFs (synthetic_fig4.h, fig4_scene.h).
//
// based on: Miandji, Kronander & Unger 2013, Section 5 and Figure 4 (a glossy sphere lit by
// three small spherical lights, roughness 0.5 / 0.05 / 0.005, 32x32 points, 32x16
// directions); Walter et al. 2007 (GGX); Heitz 2014 (height-correlated Smith G2); Heitz 2018
// (visible-normal sampling); Ashikhmin & Shirley 2000 (coupled diffuse); Veach 1997, Ch. 9
// (MIS); Duff et al. 2017 (orthonormal basis); Cranley & Patterson 1976 (shifted point sets).
//
// Why direct lighting only: the sphere is convex and the lights are above the ground, so the
// only occlusion is the sphere's own horizon and each HRDF value is an integral we can
// estimate with low noise; the ground's indirect light would need a path tracer and adds only
// low-frequency content.
#include "slf/cook/eval/synthetic_fig4.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "slf/math/concentric_map.h"
#include "slf/cook/eval/fig4_scene.h"
#include "slf/math/ycbcr.h"

namespace slf::cook {
namespace fig4 {
namespace {

constexpr double kPi = std::numbers::pi;
// Ashikhmin & Shirley 2000, Eq. 5: the constant that makes their diffuse term conserve energy.
constexpr double kDiffuseNorm = 28.0 / (23.0 * kPi);

glm::dvec3 to_local(const TangentFrame& f, glm::dvec3 w) {
  return {glm::dot(w, glm::dvec3(f.t)), glm::dot(w, glm::dvec3(f.b)), glm::dot(w, glm::dvec3(f.n))};
}

// Duff et al. 2017, Listing 3: a branchless orthonormal basis (t, b) around unit n.
void orthonormal_basis(glm::dvec3 n, glm::dvec3& t, glm::dvec3& b) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z);
  const double c = n.x * n.y * a;
  t = {1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x};
  b = {c, sign + n.y * n.y * a, -n.y};
}

double luminance(glm::dvec3 rgb) {
  return static_cast<double>(kLumaR) * rgb.x + static_cast<double>(kLumaG) * rgb.y +
         static_cast<double>(kLumaB) * rgb.z;
}

// The base-2 radical inverse (van der Corput) of i: its bits mirrored about the binary point.
double radical_inverse_2(std::uint32_t i) {
  i = (i << 16) | (i >> 16);
  i = ((i & 0x00FF00FFu) << 8) | ((i & 0xFF00FF00u) >> 8);
  i = ((i & 0x0F0F0F0Fu) << 4) | ((i & 0xF0F0F0F0u) >> 4);
  i = ((i & 0x33333333u) << 2) | ((i & 0xCCCCCCCCu) >> 2);
  i = ((i & 0x55555555u) << 1) | ((i & 0xAAAAAAAAu) >> 1);
  return static_cast<double>(i) * 0x1p-32;
}

// x + s for x, s in [0, 1), wrapped into [0, 1).
double wrap_add(double x, double s) {
  const double v = x + s;
  return v >= 1.0 ? v - 1.0 : v;
}

// One use of a HammersleySet: the shift of the first coordinate and the rotation that shifts
// the azimuth. Draws 2 numbers.
struct Shift {
  double x;
  double cos_d;
  double sin_d;
};

Shift draw_shift(Rng& rng) {
  const double x = rng.uniform();
  const double delta = 2.0 * kPi * rng.uniform();
  return {x, std::cos(delta), std::sin(delta)};
}

// Point p of a set under shift s: u1 in [0, 1) and the azimuth's cosine and sine.
struct ShiftedPoint {
  double u1;
  double cos_phi;
  double sin_phi;
};

ShiftedPoint shifted(const HammersleySet::Point& p, const Shift& s) {
  return {wrap_add(p.x, s.x), p.cos_phi * s.cos_d - p.sin_phi * s.sin_d,
          p.sin_phi * s.cos_d + p.cos_phi * s.sin_d};
}

// Uniform in solid angle: cos(theta) uniform in [cos_max, 1] (Archimedes' hat-box theorem).
// (t, b) may be the cone's basis rotated about the axis.
glm::dvec3 cone_direction(const LightCone& cone, double u1, double cos_phi, double sin_phi) {
  const double cos_t = 1.0 - u1 * cone.one_minus_cos_max;
  const double sin_t = std::sqrt(std::max(1.0 - cos_t * cos_t, 0.0));
  return cone.t * (sin_t * cos_phi) + cone.b * (sin_t * sin_phi) + cone.axis * cos_t;
}

// Heitz 2018, Listing 1, from the point on the unit disc (r cos phi, r sin phi) on: warp it to
// the visible half of the stretched hemisphere, lift it, unstretch. Returns the microfacet
// normal unnormalised (its length is irrelevant to the reflection, which divides by it).
glm::dvec3 vndf_normal_unnormalised(const OutgoingDirection& o, double alpha, double r, double cos_phi,
                                    double sin_phi) {
  const double p1 = r * cos_phi;
  const double s = 0.5 * (1.0 + o.vh.z);
  const double p2 = (1.0 - s) * std::sqrt(std::max(1.0 - p1 * p1, 0.0)) + s * r * sin_phi;
  const glm::dvec3 nh = p1 * o.t1 + p2 * o.t2 + std::sqrt(std::max(1.0 - p1 * p1 - p2 * p2, 0.0)) * o.vh;
  return {alpha * nh.x, alpha * nh.y, std::max(nh.z, 0.0)};
}

// wo mirrored about the (unnormalised) microfacet normal n: 2 (wo.n) n / |n|^2 - wo.
glm::dvec3 reflect_about(glm::dvec3 wo, glm::dvec3 n) {
  return (2.0 * glm::dot(wo, n) / glm::dot(n, n)) * n - wo;
}

// What MIS needs of the specular lobe at one (wi, wo): the integrand's BRDF-cosine product and
// the VNDF density, which share the half vector and D. Requires unit wi and wo above the
// horizon.
struct SpecularEval {
  double f_cos = 0.0; // f_s(wi, wo) * wi.z
  double pdf = 0.0;   // ggx_vndf_pdf(wo, wi)
};

SpecularEval eval_specular(const GlossyMaterial& m, glm::dvec3 wi, const OutgoingDirection& o) {
  // The half vector is s / |s| with s = wi + wo; rather than normalise it: cos^2(theta_h) =
  // s.z^2 / |s|^2 turns ggx_d into a2 |s|^4 / (pi (|s.xy|^2 + a2 s.z^2)^2), free of the
  // cancellation in 1 - cos^2 when alpha is tiny, and wi.h = |s| / 2 for unit wi and wo.
  const glm::dvec3 s = wi + o.wo;
  const double a2 = m.alpha * m.alpha;
  const double sxy2 = s.x * s.x + s.y * s.y;
  const double s2 = sxy2 + s.z * s.z;
  const double den = sxy2 + a2 * s.z * s.z;
  if (!(den > 0.0)) return {};
  const double d = a2 * s2 * s2 / (kPi * den * den);
  // G2 = 1 / (1 + Lambda_i + Lambda_o) with Lambda_i = (len_i / wi.z - 1) / 2, as in
  // outgoing_direction, multiplied through by wi.z.
  const double len_i = std::sqrt(wi.z * wi.z + a2 * (wi.x * wi.x + wi.y * wi.y));
  const double g2 = wi.z / (wi.z * (0.5 + o.lambda) + 0.5 * len_i);
  const double f = fresnel_schlick(m.f0, 0.5 * std::sqrt(s2));
  // f_s * wi.z = D G2 F / (4 wo.z): the BRDF's wi.z cancels against the cosine.
  const double d_4cos_o = d * o.inv_4cos;
  return {d_4cos_o * g2 * f, o.g1 * d_4cos_o};
}

// Integral over the cone of L_e weight(wi.z) max(0, wi.z) dwi by uniform cone sampling.
template <class Weight>
glm::dvec3 cone_integral(const LightCone& cone, const HammersleySet& set, Rng& rng, Weight weight) {
  if (!cone.visible) return glm::dvec3(0.0);
  const Shift shift = draw_shift(rng);
  double sum = 0.0;
  for (int i = 0; i < set.size(); ++i) {
    const ShiftedPoint u = shifted(set[i], shift);
    const glm::dvec3 wi = cone_direction(cone, u.u1, u.cos_phi, u.sin_phi);
    if (wi.z > 0.0) sum += weight(wi.z) * wi.z; // below the horizon: self-shadowed
  }
  return cone.radiance * (sum / (static_cast<double>(set.size()) * cone.pdf));
}

// The shifts of one light's cone and VNDF sample sets. Draws 4 numbers.
struct LightShifts {
  Shift cone;
  Shift ggx;
};

LightShifts draw_light_shifts(Rng& rng) {
  const Shift cone = draw_shift(rng);
  return {cone, draw_shift(rng)};
}

// One sample of each strategy for one light from one point of a set (under independent
// shifts), combined by the power heuristic with equal counts (Veach 1997, Eq. 9.13): a sample
// of strategy s adds f cos p_s / (p_cone^2 + p_ggx^2). Cone samples carry the estimate where
// the lobe is wider than the light (alpha = 0.5), VNDF samples where it is narrower
// (alpha = 0.005). Returns the factor of the light's radiance.
double specular_pair(const GlossyMaterial& m, const LightCone& cone, const OutgoingDirection& o,
                     const HammersleySet::Point& point, const LightShifts& shifts) {
  const double pc = cone.pdf;
  double sum = 0.0;
  {
    const ShiftedPoint u = shifted(point, shifts.cone);
    const glm::dvec3 wi = cone_direction(cone, u.u1, u.cos_phi, u.sin_phi);
    if (wi.z > 0.0) {
      const SpecularEval e = eval_specular(m, wi, o);
      if (e.f_cos > 0.0) sum += e.f_cos * pc / (pc * pc + e.pdf * e.pdf);
    }
  }
  {
    const ShiftedPoint u = shifted(point, shifts.ggx);
    const glm::dvec3 wi =
        reflect_about(o.wo, vndf_normal_unnormalised(o, m.alpha, std::sqrt(u.u1), u.cos_phi, u.sin_phi));
    if (wi.z > 0.0 && cone_contains(cone, wi)) { // a sample that misses the light adds 0
      const SpecularEval e = eval_specular(m, wi, o);
      if (e.f_cos > 0.0) sum += e.f_cos * e.pdf / (pc * pc + e.pdf * e.pdf);
    }
  }
  return sum;
}

// Fisher-Yates: a uniformly random permutation of 0..n-1 into `perm`.
void shuffle_indices(std::vector<int>& perm, Rng& rng) {
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = static_cast<int>(i);
  for (std::size_t i = perm.size(); i > 1; --i) std::swap(perm[i - 1], perm[rng.below(i)]);
}

} // namespace

Fig4Scene make_fig4_scene(double alpha) {
  Fig4Scene s;
  s.material.alpha = alpha;
  // Three lights 3.8-4.3 from the centre in well separated directions (front-right-top,
  // left-top, back-low), so the sphere is lit from three sides. Each subtends under 2.5
  // degrees, so at alpha = 0.005 the highlight is the light's own disc, as in the paper.
  // All are above the ground (y = -1), so the segment from any sphere point (y >= -1) to any
  // light stays above it: the ground never occludes a light.
  s.lights[0] = {{2.6, 2.8, 1.4}, 0.12, glm::dvec3(1.0, 0.8, 0.6) * 40.0};  // warm, Y = 33.1
  s.lights[1] = {{-3.2, 1.2, 1.6}, 0.15, glm::dvec3(0.6, 0.8, 1.0) * 30.0}; // cool, Y = 23.2
  s.lights[2] = {{0.8, -0.3, -4.2}, 0.10, glm::dvec3(25.0)};                // white, Y = 25
  return s;
}

double peak_luminance(const Fig4Scene& scene) {
  double peak = 0.0;
  for (const auto& l : scene.lights) peak = std::max(peak, luminance(l.radiance));
  return peak;
}

double specular_brdf(const GlossyMaterial& m, glm::dvec3 wi, glm::dvec3 wo) {
  if (wi.z <= 0.0 || wo.z <= 0.0) return 0.0;
  return eval_specular(m, wi, outgoing_direction(wo, m.alpha)).f_cos / wi.z;
}

glm::dvec3 diffuse_brdf(const GlossyMaterial& m, glm::dvec3 wi, glm::dvec3 wo) {
  if (wi.z <= 0.0 || wo.z <= 0.0) return glm::dvec3(0.0);
  return m.albedo * (kDiffuseNorm * (1.0 - m.f0) * diffuse_falloff(wi.z) * diffuse_falloff(wo.z));
}

glm::dvec3 glossy_brdf(const GlossyMaterial& m, glm::dvec3 wi, glm::dvec3 wo) {
  return diffuse_brdf(m, wi, wo) + glm::dvec3(specular_brdf(m, wi, wo));
}

LightCone light_cone(const SphereLight& light, glm::dvec3 p, const TangentFrame& frame) {
  LightCone c;
  const glm::dvec3 to_light = to_local(frame, light.centre - p);
  const double dist = glm::length(to_light);
  const double sin_max = light.radius / dist;
  c.axis = to_light / dist;
  c.cos_max = std::sqrt(std::max(1.0 - sin_max * sin_max, 0.0));
  c.one_minus_cos_max = sin_max * sin_max / (1.0 + c.cos_max);
  c.pdf = 1.0 / (2.0 * kPi * c.one_minus_cos_max);
  c.radiance = light.radiance;
  // The cone's top is at elevation asin(axis.z) + asin(sin_max): above the horizon iff
  // axis.z > -sin_max.
  c.visible = c.axis.z > -sin_max;
  orthonormal_basis(c.axis, c.t, c.b);
  return c;
}

glm::dvec3 sample_cone(const LightCone& cone, glm::dvec2 u) {
  const double phi = 2.0 * kPi * u.y;
  return cone_direction(cone, u.x, std::cos(phi), std::sin(phi));
}

bool cone_contains(const LightCone& cone, glm::dvec3 w) { return glm::dot(w, cone.axis) >= cone.cos_max; }

OutgoingDirection outgoing_direction(glm::dvec3 wo, double alpha) {
  OutgoingDirection o;
  o.wo = wo;
  // One length serves Lambda and Heitz 2018's stretched direction: with
  // len = |(alpha wo.x, alpha wo.y, wo.z)|, sqrt(1 + alpha^2 tan^2) = len / wo.z.
  const double sin2 = wo.x * wo.x + wo.y * wo.y;
  const double len = std::sqrt(wo.z * wo.z + alpha * alpha * sin2);
  const double inv_z = 1.0 / wo.z;
  o.lambda = 0.5 * (len * inv_z - 1.0);
  o.g1 = 2.0 * wo.z / (wo.z + len); // 1 / (1 + lambda)
  o.inv_4cos = 0.25 * inv_z;
  const double inv_len = 1.0 / len;
  o.vh = {alpha * wo.x * inv_len, alpha * wo.y * inv_len, wo.z * inv_len};
  // Heitz 2018, Listing 1's T1 = normalize(-vh.y, vh.x, 0), which alpha does not change.
  o.t1 = sin2 > 0.0 ? glm::dvec3(-wo.y, wo.x, 0.0) / std::sqrt(sin2) : glm::dvec3(1.0, 0.0, 0.0);
  o.t2 = glm::cross(o.vh, o.t1);
  return o;
}

glm::dvec3 sample_ggx_vndf(glm::dvec3 wo, double alpha, glm::dvec2 u) {
  const double phi = 2.0 * kPi * u.y;
  return glm::normalize(
      vndf_normal_unnormalised(outgoing_direction(wo, alpha), alpha, std::sqrt(u.x), std::cos(phi), std::sin(phi)));
}

double ggx_vndf_pdf(glm::dvec3 wo, glm::dvec3 wi, double alpha) {
  if (wo.z <= 0.0) return 0.0;
  const glm::dvec3 sum = wi + wo;
  const double len = glm::length(sum);
  if (!(len > 0.0)) return 0.0;
  const glm::dvec3 h = sum / len;
  if (glm::dot(wo, h) <= 0.0) return 0.0;
  return smith_g1(wo.z, alpha) * ggx_d(h.z, alpha) / (4.0 * wo.z);
}

HammersleySet::HammersleySet(int n) {
  points_.reserve(static_cast<std::size_t>(std::max(n, 1)));
  for (int i = 0; i < n; ++i) {
    const double y = radical_inverse_2(static_cast<std::uint32_t>(i));
    const double phi = 2.0 * kPi * y;
    points_.push_back({static_cast<double>(i) / static_cast<double>(n), y, std::cos(phi), std::sin(phi)});
  }
}

glm::dvec3 light_irradiance(const LightCone& cone, const HammersleySet& set, Rng& rng) {
  return cone_integral(cone, set, rng, [](double) { return 1.0; });
}

glm::dvec3 light_diffuse_irradiance(const LightCone& cone, const HammersleySet& set, Rng& rng) {
  return cone_integral(cone, set, rng, diffuse_falloff);
}

glm::dvec3 light_specular(const GlossyMaterial& m, const LightCone& cone, const OutgoingDirection& o,
                          const HammersleySet& set, Rng& rng) {
  if (!cone.visible) return glm::dvec3(0.0);
  const LightShifts shifts = draw_light_shifts(rng);
  double sum = 0.0;
  for (int i = 0; i < set.size(); ++i) sum += specular_pair(m, cone, o, set[i], shifts);
  return cone.radiance * (sum / static_cast<double>(set.size()));
}

PointLighting prepare_point(const Fig4Scene& scene, glm::dvec3 p, const TangentFrame& frame,
                            const HammersleySet& diffuse_set, Rng& rng) {
  PointLighting pl;
  glm::dvec3 irradiance(0.0);
  for (std::size_t k = 0; k < scene.lights.size(); ++k) {
    pl.cones[k] = light_cone(scene.lights[k], p, frame);
    irradiance += light_diffuse_irradiance(pl.cones[k], diffuse_set, rng);
  }
  pl.diffuse = scene.material.albedo * (kDiffuseNorm * (1.0 - scene.material.f0)) * irradiance;
  return pl;
}

glm::dvec3 diffuse_radiance(const PointLighting& point, glm::dvec3 wo) {
  if (wo.z <= 0.0) return glm::dvec3(0.0);
  return point.diffuse * diffuse_falloff(wo.z);
}

glm::dvec3 outgoing_radiance(const Fig4Scene& scene, const PointLighting& point, glm::dvec3 wo,
                             const HammersleySet& specular_set, Rng& rng) {
  if (wo.z <= 0.0) return glm::dvec3(0.0);
  const OutgoingDirection o = outgoing_direction(wo, scene.material.alpha);
  glm::dvec3 l = diffuse_radiance(point, wo);
  for (const LightCone& cone : point.cones) l += light_specular(scene.material, cone, o, specular_set, rng);
  return l;
}

glm::dvec3 cell_radiance(const Fig4Scene& scene, const PointLighting& point, const CellSampling& cell,
                         const HammersleySet& set, Rng& rng) {
  // Facing away from every light (self-shadowed), a point reflects nothing.
  if (std::none_of(point.cones.begin(), point.cones.end(), [](const LightCone& c) { return c.visible; }))
    return glm::dvec3(0.0);
  const double inv_s = 1.0 / static_cast<double>(cell.strata);
  const int n = set.size();
  std::vector<int> perm(static_cast<std::size_t>(n));
  glm::dvec3 sum(0.0);
  for (int a = 0; a < cell.strata; ++a) {
    for (int b = 0; b < cell.strata; ++b) {
      // Per stratum: one shift of the set for the outgoing directions and a random pairing of
      // them with the set's points for the light samples (padding, Kollig & Keller 2002), so
      // the 4D pattern is stratified in both the wo and the wi plane without correlating them.
      const glm::dvec2 wo_shift{rng.uniform(), rng.uniform()};
      shuffle_indices(perm, rng);
      std::array<LightShifts, 3> shifts{};
      for (std::size_t k = 0; k < point.cones.size(); ++k)
        if (point.cones[k].visible) shifts[k] = draw_light_shifts(rng);
      for (int i = 0; i < n; ++i) {
        const HammersleySet::Point& q = set[perm[static_cast<std::size_t>(i)]];
        const glm::vec2 s{static_cast<float>((a + wrap_add(q.x, wo_shift.x)) * inv_s),
                          static_cast<float>((b + wrap_add(q.y, wo_shift.y)) * inv_s)};
        // Unit to float precision, which is all the estimate needs.
        const glm::dvec3 wo(cell_direction(cell.m1, cell.m2, cell.xi1, cell.xi2, s));
        if (wo.z <= 0.0) continue; // only float rounding at the horizon; measure zero
        const OutgoingDirection o = outgoing_direction(wo, scene.material.alpha);
        glm::dvec3 l = diffuse_radiance(point, wo);
        for (std::size_t k = 0; k < point.cones.size(); ++k) {
          const LightCone& cone = point.cones[k];
          if (cone.visible) l += cone.radiance * specular_pair(scene.material, cone, o, set[i], shifts[k]);
        }
        sum += l;
      }
    }
  }
  return sum / static_cast<double>(cell.strata * cell.strata * n);
}

} // namespace fig4

namespace {

// The diffuse term runs once per point, so it takes this many times the specular's samples.
constexpr int kDiffuseSampleFactor = 16;

void check_range(std::string_view name, double value, double lo, double hi, bool open_lo) {
  const bool ok = (open_lo ? value > lo : value >= lo) && value <= hi; // NaN fails both
  if (!ok)
    throw std::invalid_argument(fmt::format("make_fig4_sphere: {} = {} is outside {}{}, {}]", name, value,
                                            open_lo ? "(" : "[", lo, hi));
}

void validate(const Fig4Params& p) {
  check_range("roughness", p.roughness, 0.0, 1.0, true);
  check_range("spatial", p.spatial, 1, 1024, false);
  check_range("m1", p.m1, 1, 256, false);
  check_range("m2", p.m2, 1, 256, false);
  check_range("cell_samples", p.cell_samples, 1, 16, false);
  check_range("light_samples", p.light_samples, 1, 1024, false);
  // Each range alone is sane, their product need not be: refuse what could not be allocated
  // (3 float planes) with a message, instead of failing in the allocator.
  constexpr double kMaxValues = 1u << 28; // 3 GiB of planes
  const double values = static_cast<double>(p.spatial) * p.spatial * p.m1 * p.m2;
  if (values > kMaxValues)
    throw std::invalid_argument(fmt::format("make_fig4_sphere: spatial^2 * m1 * m2 = {:g} values exceed the limit of {:g}",
                                            values, kMaxValues));
}

struct SpherePoint {
  glm::dvec3 position; // = the normal: unit sphere at the origin
  TangentFrame frame;
};

// Point `index` = j * spatial + i, equal-area over the sphere: azimuth phi from i and
// cos(theta) = y from j, so points are spread evenly. The tangent follows d/dphi; no point
// sits exactly on a pole, and frame_from_normal_tangent falls back to the normal-only frame
// wherever the tangent would degenerate.
SpherePoint sphere_point(int spatial, std::size_t index) {
  const auto s = static_cast<double>(spatial);
  const auto i = static_cast<double>(index % static_cast<std::size_t>(spatial));
  const auto j = static_cast<double>(index / static_cast<std::size_t>(spatial));
  const double phi = 2.0 * std::numbers::pi * (i + 0.5) / s;
  const double cos_t = 1.0 - 2.0 * (j + 0.5) / s;
  const double sin_t = std::sqrt(std::max(1.0 - cos_t * cos_t, 0.0));
  const glm::dvec3 n{sin_t * std::cos(phi), cos_t, sin_t * std::sin(phi)};
  const glm::dvec4 tangent{-std::sin(phi), 0.0, std::cos(phi), 1.0};
  return {n, frame_from_normal_tangent(glm::vec3(n), glm::vec4(tangent))};
}

struct SampleSets {
  fig4::HammersleySet diffuse;
  fig4::HammersleySet specular;
};

void bake_point(const fig4::Fig4Scene& scene, const Fig4Params& params, const SampleSets& sets,
                std::size_t index, RawSlf& slf) {
  const SpherePoint sp = sphere_point(params.spatial, index);
  Rng rng(derive_seed(params.seed, index));
  const fig4::PointLighting lighting = fig4::prepare_point(scene, sp.position, sp.frame, sets.diffuse, rng);
  fig4::CellSampling cell{params.m1, params.m2, 0, 0, params.cell_samples};
  for (cell.xi1 = 0; cell.xi1 < params.m1; ++cell.xi1) {
    for (cell.xi2 = 0; cell.xi2 < params.m2; ++cell.xi2) {
      const glm::dvec3 rgb = fig4::cell_radiance(scene, lighting, cell, sets.specular, rng);
      const glm::vec3 ycc = rgb_to_ycbcr(glm::vec3(rgb));
      slf.plane(PlaneId::y).at(index, cell.xi1, cell.xi2) = ycc.x;
      slf.plane(PlaneId::cb).at(index, cell.xi1, cell.xi2) = ycc.y;
      slf.plane(PlaneId::cr).at(index, cell.xi1, cell.xi2) = ycc.z;
    }
  }
}

} // namespace

RawSlf make_fig4_sphere(const Fig4Params& params) {
  validate(params);
  const fig4::Fig4Scene scene = fig4::make_fig4_scene(params.roughness);
  const SampleSets sets{fig4::HammersleySet(params.light_samples * kDiffuseSampleFactor),
                        fig4::HammersleySet(params.light_samples)};
  const auto n = static_cast<std::size_t>(params.spatial) * static_cast<std::size_t>(params.spatial);
  RawSlf slf = make_raw_slf(n, params.m1, params.m2);
  slf.name = fmt::format("fig4_sphere_a{}", params.roughness);
  slf.peak = static_cast<float>(fig4::peak_luminance(scene));
  // One task per point; each point draws only from its own stream and writes only its own
  // HRDFs, so the result does not depend on scheduling or the thread count.
  tbb::task_arena arena(params.threads > 0 ? params.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) bake_point(scene, params, sets, i, slf);
    });
  });
  return slf;
}

} // namespace slf::cook
