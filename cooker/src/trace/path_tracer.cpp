// SPDX-License-Identifier: Apache-2.0
// based on: Veach 1997, PhD thesis, Ch. 9 (multiple importance sampling, power heuristic,
// Eq. 9.13) and Ch. 10; Arvo & Kirk 1990, "Particle Transport and Image Synthesis" (Russian
// roulette); Pharr, Jakob & Humphreys, PBRT 4th ed., Sec. 13.4 (the path integrator's
// structure: emission at BSDF-sampled vertices weighted against light sampling).
#include "slf/cook/trace/path_tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace slf::cook {
namespace {

// Uniform float in [0, 1): a double from Rng can round up to 1.0f.
float uniform_float(Rng& rng) {
  return std::min(static_cast<float>(rng.uniform()), std::nextafter(1.0f, 0.0f));
}

bool is_black(Spectrum s) { return !(s.x > 0.0f || s.y > 0.0f || s.z > 0.0f); }

float max_component(Spectrum s) { return std::max(s.x, std::max(s.y, s.z)); }

// TangentFrame::to_local / to_world (tangent_frame.cpp), the same arithmetic, inlined.
inline glm::vec3 to_local(const TangentFrame& f, glm::vec3 w) {
  return {glm::dot(w, f.t), glm::dot(w, f.b), glm::dot(w, f.n)};
}
inline glm::vec3 to_world(const TangentFrame& f, glm::vec3 w) { return w.x * f.t + w.y * f.b + w.z * f.n; }

} // namespace

float power_heuristic(float pa, float pb) {
  const double a = static_cast<double>(pa) * pa, b = static_cast<double>(pb) * pb;
  if (std::isinf(a)) return 1.0f;
  return a + b > 0.0 ? static_cast<float>(a / (a + b)) : 0.0f;
}

PathTracer::PathTracer(const EmbreeScene& geometry, const Lights& lights, PathTracerSettings settings)
    : geometry_(&geometry), lights_(&lights), settings_(settings) {
  if (settings.max_bounces < 0 || settings.russian_roulette_bounces < 0)
    throw std::invalid_argument("path tracer: max_bounces and russian_roulette_bounces must be >= 0");
  const Scene& scene = geometry.scene();
  materials_.resize(scene.materials.size());
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    MaterialCache& c = materials_[i];
    c.constant = !m.base_color_texture.present() && !m.metallic_roughness_texture.present() &&
                 !m.normal_texture.present() && !m.emissive_texture.present() && !m.specular_texture.present() &&
                 !m.specular_color_texture.present();
    if (!c.constant) continue;
    const MaterialInputs in{};
    c.bsdf = evaluate_material(m, scene.images, in);
    c.emitted = emitted_radiance(m, scene.images, in);
  }
}

void PathTracer::shade(const SurfaceHit& hit, glm::vec3 w_o, Vertex& v) const {
  const Scene& scene = geometry_->scene();
  const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
  const MaterialCache& cache = materials_[static_cast<std::size_t>(hit.material)];
  // A material without textures evaluates to the same Bsdf everywhere COLOR_0 is 1 (the
  // cached value is evaluate_material's own result, so nothing changes but the time).
  const bool cached = cache.constant && hit.color == glm::vec4(1.0f);
  const MaterialInputs in{hit.uv, hit.color};
  v.frame = cached ? hit.frame() : shading_frame(m, scene.images, in, hit.frame(), hit.has_tangent);
  v.geometric_normal = hit.geometric_normal;
  const bool front = glm::dot(w_o, hit.geometric_normal) >= 0.0f;
  if (!front) {
    // Seen from behind: turn the frame over (n and b flip, so it stays right-handed).
    v.geometric_normal = -v.geometric_normal;
    v.frame.n = -v.frame.n;
    v.frame.b = -v.frame.b;
  }
  if (cached) {
    v.bsdf = &cache.bsdf;
  } else {
    v.own = evaluate_material(m, scene.images, in);
    v.bsdf = &v.own;
  }
  v.emitted = Spectrum(0.0f);
  if (front || m.double_sided) v.emitted = cached ? cache.emitted : emitted_radiance(m, scene.images, in);
}

ShadingPoint PathTracer::shading_point(const SurfaceHit& hit, glm::vec3 w_o) const {
  Vertex v;
  shade(hit, w_o, v);
  ShadingPoint sp;
  sp.frame = v.frame;
  sp.geometric_normal = v.geometric_normal;
  sp.bsdf = *v.bsdf;
  sp.emitted = v.emitted;
  return sp;
}

Spectrum PathTracer::radiance(const Ray& ray, Rng& rng) const {
  SurfaceHit hit;
  const bool found = geometry_->intersect(ray, hit);
  Ray sphere_ray = ray;
  if (found) sphere_ray.tmax = hit.t;
  if (const auto sphere = lights_->intersect_spheres(sphere_ray)) return sphere->radiance;
  const glm::vec3 w_o = -glm::normalize(ray.direction);
  if (!found) return lights_->environment(-w_o);
  Vertex v;
  shade(hit, w_o, v);
  return v.emitted + reflected(hit, w_o, v, rng);
}

Spectrum PathTracer::outgoing_radiance(const SurfaceHit& hit, glm::vec3 w_o, Rng& rng, int samples) const {
  if (samples < 1) throw std::invalid_argument("outgoing_radiance: samples must be >= 1");
  Vertex v;
  shade(hit, w_o, v);
  Spectrum sum(0.0f);
  for (int i = 0; i < samples; ++i) sum += reflected(hit, w_o, v, rng);
  return v.emitted + sum / static_cast<float>(samples);
}

Spectrum PathTracer::outgoing_radiance(const SurfaceHit& hit, const ShadingPoint& sp, glm::vec3 w_o, Rng& rng,
                                       int samples) const {
  if (samples < 1) throw std::invalid_argument("outgoing_radiance: samples must be >= 1");
  Vertex v;
  v.frame = sp.frame;
  v.geometric_normal = sp.geometric_normal;
  v.bsdf = &sp.bsdf;
  v.emitted = sp.emitted;
  Spectrum sum(0.0f);
  for (int i = 0; i < samples; ++i) sum += reflected(hit, w_o, v, rng);
  return v.emitted + sum / static_cast<float>(samples);
}

Spectrum PathTracer::reflected(const SurfaceHit& first, glm::vec3 w_o, const Vertex& first_v, Rng& rng) const {
  Spectrum L(0.0f);
  Spectrum beta(1.0f);
  // The current vertex, and two slots that the following vertices alternate between (no
  // SurfaceHit or Bsdf is copied along the path).
  const SurfaceHit* hit = &first;
  const Vertex* sp = &first_v;
  std::optional<SurfaceHit> hits[2]; // constructed when a ray first reaches a surface
  std::optional<Vertex> verts[2];
  int slot = 0;
  glm::vec3 wo = w_o;
  const bool has_lights = !lights_->empty();
  // `bounce` is the number of reflections of the paths that leave this vertex.
  for (int bounce = 1; bounce <= settings_.max_bounces; ++bounce) {
    const Bsdf& bsdf = *sp->bsdf;
    const glm::vec3 wo_local = to_local(sp->frame, wo);
    if (!(wo_local.z > 0.0f)) break;
    // The lobe choice and the per-wo GGX terms, shared by the light and the BSDF sample.
    const BsdfOutgoing bo = bsdf.outgoing(wo_local);

    // Next-event estimation.
    if (has_lights && bsdf.has_smooth()) {
      const glm::vec3 u(uniform_float(rng), uniform_float(rng), uniform_float(rng));
      if (const auto ls = lights_->sample(hit->position, sp->frame.n, u);
          ls && glm::dot(ls->wi, sp->geometric_normal) > 0.0f) {
        const glm::vec3 wi_local = to_local(sp->frame, ls->wi);
        float bsdf_pdf = 0.0f;
        const Spectrum f = bsdf.eval_pdf(bo, wi_local, bsdf_pdf);
        if (!is_black(f) && !is_black(ls->radiance)) {
          const Ray shadow = spawn_ray(*hit, ls->wi, ls->distance);
          // Spherical lights are not in the Embree scene: they block shadow rays too.
          if (!lights_->spheres_occlude(shadow, ls->sphere) && !geometry_->occluded(shadow)) {
            const float w = ls->delta ? 1.0f : power_heuristic(ls->pdf, bsdf_pdf);
            L += beta * f * ls->radiance * (wi_local.z * w / ls->pdf);
          }
        }
      }
    }

    // Continue along a BSDF sample.
    const glm::vec2 u2(uniform_float(rng), uniform_float(rng));
    const std::optional<BsdfSample> bs = bsdf.sample(bo, u2, uniform_float(rng));
    if (!bs) break;
    const glm::vec3 wi = glm::normalize(to_world(sp->frame, bs->wi));
    if (!(glm::dot(wi, sp->geometric_normal) > 0.0f)) break;
    beta *= bs->weight;
    if (is_black(beta)) break;

    const Ray ray = spawn_ray(*hit, wi);
    SurfaceHit& next = hits[slot] ? *hits[slot] : hits[slot].emplace();
    const bool found = geometry_->intersect(ray, next);
    Ray sphere_ray = ray;
    if (found) sphere_ray.tmax = next.t;
    if (const auto sphere = lights_->intersect_spheres(sphere_ray)) {
      const float w = bs->delta ? 1.0f : power_heuristic(bs->pdf, lights_->pdf_sphere(sphere->light, hit->position));
      L += beta * sphere->radiance * w;
      break; // spherical lights absorb
    }
    if (!found) {
      const Spectrum le = lights_->environment(wi);
      if (!is_black(le)) {
        const float w = bs->delta ? 1.0f : power_heuristic(bs->pdf, lights_->pdf_environment(sp->frame.n, wi));
        L += beta * le * w;
      }
      break;
    }
    Vertex& sp_next = verts[slot] ? *verts[slot] : verts[slot].emplace();
    shade(next, -wi, sp_next);
    if (!is_black(sp_next.emitted)) {
      const float w = bs->delta ? 1.0f : power_heuristic(bs->pdf, lights_->pdf_area(hit->position, next));
      L += beta * sp_next.emitted * w;
    }

    if (bounce >= settings_.russian_roulette_bounces && bounce < settings_.max_bounces) {
      const float q = std::min(0.95f, max_component(beta));
      if (uniform_float(rng) >= q) break;
      beta /= q;
    }
    hit = &next;
    wo = -wi;
    sp = &sp_next;
    slot ^= 1;
  }
  return L;
}

} // namespace slf::cook
