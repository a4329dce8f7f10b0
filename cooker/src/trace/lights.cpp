// SPDX-License-Identifier: Apache-2.0
// based on: Veach 1997, PhD thesis, Ch. 9 (light selection and densities for multiple
// importance sampling); Shirley, Wang & Zimmerman 1996, "Monte Carlo Techniques for Direct
// Lighting Calculations" (uniform cone sampling of spheres, uniform triangle sampling); Pharr,
// Jakob & Humphreys, PBRT 4th ed., Sec. 12.1-12.5 (light power estimates, piecewise-constant
// environment sampling); KHR_lights_punctual (spot falloff, range window).
#include "slf/cook/trace/lights.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

namespace slf::cook {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kInf = std::numeric_limits<float>::infinity();

bool finite(Spectrum v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Index of the first cdf entry > u (cdf ascending, last = 1), clamped to the last entry.
std::size_t find_interval(const std::vector<float>& cdf, float u) {
  if (cdf.size() <= 8) { // a few lights: a linear scan, the same index as the binary search
    std::size_t i = 0;
    while (i + 1 < cdf.size() && !(u < cdf[i])) ++i;
    return i;
  }
  const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
  return std::min(static_cast<std::size_t>(it - cdf.begin()), cdf.size() - 1);
}

// Turns running sums into a CDF ending exactly at 1; returns the total.
float normalise_cdf(std::vector<float>& cdf) {
  const float total = cdf.empty() ? 0.0f : cdf.back();
  if (total > 0.0f) {
    for (float& c : cdf) c /= total;
    cdf.back() = 1.0f;
  }
  return total;
}

// Re-uses the part of u that chose interval i as a fresh uniform number.
float remap(const std::vector<float>& cdf, std::size_t i, float u) {
  const float lo = i == 0 ? 0.0f : cdf[i - 1];
  const float width = cdf[i] - lo;
  return width > 0.0f ? std::clamp((u - lo) / width, 0.0f, std::nextafter(1.0f, 0.0f)) : 0.0f;
}

// An orthonormal frame around the unit `axis` (Duff et al. 2017, frame_from_normal's
// arithmetic without its normalisation), and the direction at (cos_t, phi) in it.
glm::vec3 around(glm::vec3 n, float cos_t, float phi) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  const glm::vec3 t(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
  const glm::vec3 bt(b, sign + n.y * n.y * a, -n.y);
  const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
  const glm::vec3 w(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t);
  return w.x * t + w.y * bt + w.z * n;
}

float spot_falloff(const PunctualLight& l, glm::vec3 to_point) {
  const float cos_outer = std::cos(l.outer_cone_angle), cos_inner = std::cos(l.inner_cone_angle);
  const float scale = 1.0f / std::max(0.001f, cos_inner - cos_outer);
  const float a = std::clamp((glm::dot(l.direction, to_point) - cos_outer) * scale, 0.0f, 1.0f);
  return a * a;
}

float range_window(float range, float d) {
  if (!(range > 0.0f)) return 1.0f;
  const float r = d / range;
  const float w = std::clamp(1.0f - r * r * r * r, 0.0f, 1.0f);
  return w * w;
}

// Cone of a sphere (centre c, radius r) seen from p: 1 - cos(half angle), without cancellation.
float one_minus_cos_max(float d2, float r) {
  const float s2 = r * r / d2;
  return s2 / (1.0f + std::sqrt(std::max(0.0f, 1.0f - s2)));
}

// Lat-long texel of a direction (scene.h's mapping).
void latlong_uv(glm::vec3 d, float& u, float& v) {
  u = 0.5f + std::atan2(d.x, -d.z) / (2.0f * kPi);
  v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / kPi;
}

} // namespace

Lights::Lights(const EmbreeScene& geometry) : geometry_(&geometry), scene_(&geometry.scene()) {
  const Scene& scene = *scene_;
  const glm::vec3 lo = geometry.bounds_lo(), hi = geometry.bounds_hi();
  const float radius = lo.x <= hi.x ? std::max(0.5f * glm::length(hi - lo), 1e-3f) : 1.0f;

  sphere_entry_.assign(scene.lights.size(), -1);
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const PunctualLight& l = scene.lights[i];
    if (!(l.intensity >= 0.0f) || !std::isfinite(l.intensity) || !finite(l.color) || !(l.radius >= 0.0f) ||
        !std::isfinite(l.radius))
      throw std::invalid_argument("light '" + l.name + "': intensity, colour and radius must be finite and >= 0");
    const float i_lum = luminance(l.color) * l.intensity;
    float power = 0.0f;
    Kind kind = Kind::punctual;
    switch (l.type) {
    case LightType::point:
      power = 4.0f * kPi * i_lum;
      if (l.radius > 0.0f) kind = Kind::sphere;
      break;
    case LightType::spot:
      power = 2.0f * kPi * i_lum * (1.0f - 0.5f * (std::cos(l.inner_cone_angle) + std::cos(l.outer_cone_angle)));
      break;
    case LightType::directional: power = kPi * radius * radius * i_lum; break;
    }
    if (!(power > 0.0f)) continue;
    int sphere = -1;
    if (kind == Kind::sphere) {
      sphere_entry_[i] = static_cast<int>(entries_.size());
      sphere = static_cast<int>(spheres_.size());
      spheres_.push_back({l.position, l.radius, l.radius * l.radius,
                          l.color * (l.intensity / (kPi * l.radius * l.radius)), static_cast<int>(i)});
    }
    entries_.push_back({kind, static_cast<int>(i), power, sphere});
  }

  area_entry_.resize(scene.meshes.size());
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) area_entry_[m].assign(scene.meshes[m].primitives.size(), -1);
  areas_.resize(scene.area_lights.size());
  for (std::size_t a = 0; a < scene.area_lights.size(); ++a) {
    const AreaLight& al = scene.area_lights[a];
    if (al.mesh < 0 || static_cast<std::size_t>(al.mesh) >= scene.meshes.size() || al.primitive < 0 ||
        static_cast<std::size_t>(al.primitive) >= scene.meshes[static_cast<std::size_t>(al.mesh)].primitives.size())
      throw std::invalid_argument("area light " + std::to_string(a) + ": names no primitive");
    const Primitive& prim =
        scene.meshes[static_cast<std::size_t>(al.mesh)].primitives[static_cast<std::size_t>(al.primitive)];
    AreaData& d = areas_[a];
    d.mesh = al.mesh;
    d.primitive = al.primitive;
    float sum = 0.0f;
    for (std::size_t t = 0; t < prim.triangle_count(); ++t) {
      const glm::vec3 p0 = prim.positions[prim.indices[3 * t]], p1 = prim.positions[prim.indices[3 * t + 1]],
                      p2 = prim.positions[prim.indices[3 * t + 2]];
      sum += 0.5f * glm::length(glm::cross(p1 - p0, p2 - p0));
      d.cdf.push_back(sum);
    }
    d.area = normalise_cdf(d.cdf);
    const Material& mat = scene.materials[static_cast<std::size_t>(prim.material)];
    const float sides = mat.double_sided ? 2.0f : 1.0f;
    const float power = sides * kPi * d.area * luminance(mat.emission());
    if (!(power > 0.0f) || !std::isfinite(power)) continue;
    area_entry_[static_cast<std::size_t>(al.mesh)][static_cast<std::size_t>(al.primitive)] =
        static_cast<int>(entries_.size());
    entries_.push_back({Kind::area, static_cast<int>(a), power});
  }

  const Environment& env = scene.environment;
  float env_lum = 0.0f; // mean radiance luminance over the sphere
  if (env.kind == Environment::Kind::constant) {
    env_lum = luminance(env.color);
  } else if (env.kind == Environment::Kind::lat_long) {
    if (env.width <= 0 || env.height <= 0 ||
        env.rgb.size() != static_cast<std::size_t>(env.width) * static_cast<std::size_t>(env.height) * 3)
      throw std::invalid_argument("environment '" + env.hdr_path.string() + "': pixel count does not match " +
                                  std::to_string(env.width) + "x" + std::to_string(env.height));
    env_cdf_.reserve(static_cast<std::size_t>(env.width) * static_cast<std::size_t>(env.height));
    double sum = 0.0; // in double: a 4k image has 8M texels
    for (int y = 0; y < env.height; ++y) {
      const double omega = 2.0 * std::numbers::pi / env.width *
                           (std::cos(std::numbers::pi * y / env.height) - std::cos(std::numbers::pi * (y + 1) / env.height));
      for (int x = 0; x < env.width; ++x) {
        const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(env.width) + static_cast<std::size_t>(x)) * 3;
        const Spectrum c = env.color * Spectrum(env.rgb[at], env.rgb[at + 1], env.rgb[at + 2]);
        sum += std::max(0.0, static_cast<double>(luminance(c))) * omega;
        env_cdf_.push_back(static_cast<float>(sum));
      }
    }
    env_total_ = normalise_cdf(env_cdf_);
    env_lum = env_total_ / (4.0f * kPi);
  }
  const float env_power = 4.0f * kPi * kPi * radius * radius * env_lum;
  if (env_power > 0.0f && std::isfinite(env_power)) {
    env_entry_ = static_cast<int>(entries_.size());
    entries_.push_back({Kind::environment, -1, env_power});
  }

  float sum = 0.0f;
  for (const Entry& e : entries_) cdf_.push_back(sum += e.power);
  normalise_cdf(cdf_);
}

float Lights::selection_pdf(int entry) const {
  const std::size_t i = static_cast<std::size_t>(entry);
  return cdf_[i] - (i == 0 ? 0.0f : cdf_[i - 1]);
}

std::optional<LightSample> Lights::sample(glm::vec3 p, glm::vec3 n, glm::vec3 u) const {
  if (entries_.empty()) return std::nullopt;
  const std::size_t ei = find_interval(cdf_, u.x);
  const Entry& e = entries_[ei];
  const float p_sel = selection_pdf(static_cast<int>(ei));
  if (!(p_sel > 0.0f)) return std::nullopt;
  LightSample s;
  switch (e.kind) {
  case Kind::punctual: {
    const PunctualLight& l = scene_->lights[static_cast<std::size_t>(e.index)];
    s.delta = true;
    s.pdf = p_sel;
    if (l.type == LightType::directional) {
      s.wi = -l.direction;
      s.distance = kInf;
      s.radiance = l.color * l.intensity;
      return s;
    }
    const glm::vec3 to = l.position - p;
    const float d2 = glm::dot(to, to);
    if (!(d2 > 0.0f)) return std::nullopt;
    s.distance = std::sqrt(d2);
    s.wi = to / s.distance;
    float scale = range_window(l.range, s.distance) / d2;
    if (l.type == LightType::spot) scale *= spot_falloff(l, -s.wi);
    if (!(scale > 0.0f)) return std::nullopt;
    s.radiance = l.color * (l.intensity * scale);
    return s;
  }
  case Kind::sphere: {
    const Sphere& l = spheres_[static_cast<std::size_t>(e.sphere)];
    const glm::vec3 to = l.centre - p;
    const float d2 = glm::dot(to, to);
    if (!(d2 > l.r2)) return std::nullopt; // inside: the light is not seen from outside
    const float d = std::sqrt(d2);
    const float omc = one_minus_cos_max(d2, l.radius);
    const float cos_t = 1.0f - u.y * omc;
    s.wi = around(to * (1.0f / d), cos_t, 2.0f * kPi * u.z);
    // Distance along wi to the near side of the sphere.
    const float sin2 = std::max(0.0f, 1.0f - cos_t * cos_t);
    s.distance = d * cos_t - std::sqrt(std::max(0.0f, l.r2 - d2 * sin2));
    s.radiance = l.radiance;
    s.pdf = p_sel / (2.0f * kPi * omc);
    s.sphere = e.index;
    return s;
  }
  case Kind::area: {
    const float u_tri = remap(cdf_, ei, u.x);
    return sample_area(static_cast<int>(ei), p, {u.y, u.z}, u_tri);
  }
  case Kind::environment: {
    const Environment& env = scene_->environment;
    s.distance = kInf;
    if (env.kind == Environment::Kind::constant) {
      const float r = std::sqrt(u.y), phi = 2.0f * kPi * u.z;
      s.wi = frame_from_normal(n).to_world({r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u.y))});
      s.pdf = p_sel * std::max(0.0f, glm::dot(s.wi, n)) / kPi;
      s.radiance = env.color;
    } else {
      const float u_tex = remap(cdf_, ei, u.x);
      const std::size_t texel = find_interval(env_cdf_, u_tex);
      const int x = static_cast<int>(texel % static_cast<std::size_t>(env.width));
      const int y = static_cast<int>(texel / static_cast<std::size_t>(env.width));
      const float cos0 = std::cos(kPi * static_cast<float>(y) / static_cast<float>(env.height));
      const float cos1 = std::cos(kPi * static_cast<float>(y + 1) / static_cast<float>(env.height));
      const float cos_t = cos0 + u.y * (cos1 - cos0);
      const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
      const float phi = 2.0f * kPi * ((static_cast<float>(x) + u.z) / static_cast<float>(env.width) - 0.5f);
      s.wi = {sin_t * std::sin(phi), cos_t, -sin_t * std::cos(phi)};
      s.pdf = p_sel * env_texel_pdf(texel);
      s.radiance = environment(s.wi);
    }
    if (!(s.pdf > 0.0f)) return std::nullopt;
    return s;
  }
  }
  return std::nullopt;
}

std::optional<LightSample> Lights::sample_area(int entry, glm::vec3 p, glm::vec2 u, float u_tri) const {
  const Entry& e = entries_[static_cast<std::size_t>(entry)];
  const AreaData& a = areas_[static_cast<std::size_t>(e.index)];
  const std::size_t tri = find_interval(a.cdf, u_tri);
  const float su = std::sqrt(u.x);
  // Uniform on the triangle (Shirley et al. 1996): weights 1 - su for p1, u.y su for p2.
  const SurfaceHit q = geometry_->point(a.mesh, a.primitive, static_cast<std::uint32_t>(tri), {1.0f - su, u.y * su});
  const glm::vec3 to = q.position - p;
  const float d2 = glm::dot(to, to);
  if (!(d2 > 0.0f)) return std::nullopt;
  LightSample s;
  s.distance = std::sqrt(d2);
  s.wi = to / s.distance;
  const float cos_l = glm::dot(-s.wi, q.geometric_normal);
  const Material& mat = scene_->materials[static_cast<std::size_t>(q.material)];
  if (!(cos_l > 0.0f) && !mat.double_sided) return std::nullopt;
  const float abs_cos = std::abs(cos_l);
  if (!(abs_cos > 0.0f)) return std::nullopt;
  s.radiance = emitted_radiance(mat, scene_->images, {q.uv, q.color});
  s.pdf = selection_pdf(entry) * d2 / (abs_cos * a.area);
  if (!(s.pdf > 0.0f) || !std::isfinite(s.pdf)) return std::nullopt;
  return s;
}

float Lights::pdf_area(glm::vec3 p, const SurfaceHit& q) const {
  if (q.mesh < 0 || static_cast<std::size_t>(q.mesh) >= area_entry_.size()) return 0.0f;
  const auto& prims = area_entry_[static_cast<std::size_t>(q.mesh)];
  if (q.primitive < 0 || static_cast<std::size_t>(q.primitive) >= prims.size()) return 0.0f;
  const int entry = prims[static_cast<std::size_t>(q.primitive)];
  if (entry < 0) return 0.0f;
  const glm::vec3 to = q.position - p;
  const float d2 = glm::dot(to, to);
  const float abs_cos = std::abs(glm::dot(to, q.geometric_normal)) / std::sqrt(d2);
  if (!(abs_cos > 0.0f)) return 0.0f;
  const AreaData& a = areas_[static_cast<std::size_t>(entries_[static_cast<std::size_t>(entry)].index)];
  return selection_pdf(entry) * d2 / (abs_cos * a.area);
}

float Lights::env_texel_pdf(std::size_t texel) const {
  const Environment& env = scene_->environment;
  const int y = static_cast<int>(texel / static_cast<std::size_t>(env.width));
  const double omega = 2.0 * std::numbers::pi / env.width *
                       (std::cos(std::numbers::pi * y / env.height) - std::cos(std::numbers::pi * (y + 1) / env.height));
  const float p_texel = env_cdf_[texel] - (texel == 0 ? 0.0f : env_cdf_[texel - 1]);
  return omega > 0.0 ? static_cast<float>(p_texel / omega) : 0.0f;
}

float Lights::pdf_environment(glm::vec3 n, glm::vec3 wi) const {
  if (env_entry_ < 0) return 0.0f;
  const Environment& env = scene_->environment;
  const float p_sel = selection_pdf(env_entry_);
  if (env.kind == Environment::Kind::constant) return p_sel * std::max(0.0f, glm::dot(wi, n)) / kPi;
  float u = 0.0f, v = 0.0f;
  latlong_uv(wi, u, v);
  const int x = std::clamp(static_cast<int>(std::floor(u * static_cast<float>(env.width))), 0, env.width - 1);
  const int y = std::clamp(static_cast<int>(std::floor(v * static_cast<float>(env.height))), 0, env.height - 1);
  return p_sel * env_texel_pdf(static_cast<std::size_t>(y) * static_cast<std::size_t>(env.width) + static_cast<std::size_t>(x));
}

Spectrum Lights::environment(glm::vec3 wi) const {
  const Environment& env = scene_->environment;
  switch (env.kind) {
  case Environment::Kind::none: return Spectrum(0.0f);
  case Environment::Kind::constant: return env.color;
  case Environment::Kind::lat_long: break;
  }
  if (env.width <= 0 || env.height <= 0) return Spectrum(0.0f);
  float u = 0.0f, v = 0.0f;
  latlong_uv(wi, u, v);
  const int x = std::clamp(static_cast<int>(std::floor(u * static_cast<float>(env.width))), 0, env.width - 1);
  const int y = std::clamp(static_cast<int>(std::floor(v * static_cast<float>(env.height))), 0, env.height - 1);
  const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(env.width) + static_cast<std::size_t>(x)) * 3;
  return env.color * Spectrum(env.rgb[at], env.rgb[at + 1], env.rgb[at + 2]);
}

namespace {

// The near root t of |o + t d - c|^2 = r^2 (half-b form) for an origin outside the sphere;
// nullopt for an origin inside (or on) it, or a miss.
std::optional<float> sphere_near_t(const Ray& ray, glm::vec3 centre, float r2) {
  const glm::vec3 oc = ray.origin - centre;
  const float a = glm::dot(ray.direction, ray.direction);
  const float b = glm::dot(oc, ray.direction);
  const float c = glm::dot(oc, oc) - r2;
  if (!(c > 0.0f)) return std::nullopt;
  const float disc = b * b - a * c;
  if (!(disc >= 0.0f)) return std::nullopt;
  return (-b - std::sqrt(disc)) / a;
}

} // namespace

std::optional<Lights::SphereHit> Lights::intersect_spheres(const Ray& ray) const {
  std::optional<SphereHit> best;
  float t_best = ray.tmax;
  for (const Sphere& l : spheres_) {
    const std::optional<float> t = sphere_near_t(ray, l.centre, l.r2);
    if (t && *t > ray.tmin && *t < t_best) {
      t_best = *t;
      best = SphereHit{l.light, *t, l.radiance};
    }
  }
  return best;
}

bool Lights::spheres_occlude(const Ray& ray, int skip) const {
  for (const Sphere& l : spheres_) {
    if (l.light == skip) continue;
    const std::optional<float> t = sphere_near_t(ray, l.centre, l.r2);
    if (t && *t > ray.tmin && *t < ray.tmax) return true;
  }
  return false;
}

float Lights::pdf_sphere(int light, glm::vec3 p) const {
  if (light < 0 || static_cast<std::size_t>(light) >= sphere_entry_.size()) return 0.0f;
  const int entry = sphere_entry_[static_cast<std::size_t>(light)];
  if (entry < 0) return 0.0f;
  const Sphere& l = spheres_[static_cast<std::size_t>(entries_[static_cast<std::size_t>(entry)].sphere)];
  const glm::vec3 to = l.centre - p;
  const float d2 = glm::dot(to, to);
  if (!(d2 > l.r2)) return 0.0f;
  return selection_pdf(entry) / (2.0f * kPi * one_minus_cos_max(d2, l.radius));
}

} // namespace slf::cook
