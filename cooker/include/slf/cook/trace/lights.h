// SPDX-License-Identifier: Apache-2.0
// Light sampling for next-event estimation, and the densities multiple importance sampling
// needs when a BSDF-sampled ray hits an emitter.
//
// The lights of a Scene: punctual lights (point, spot, directional), small spherical lights
// (point lights with radius > 0), area lights (Scene::area_lights: emissive primitives) and
// the environment. One light is chosen per sample with probability proportional to an
// estimate of its emitted power (luminance); each density returned here includes that
// selection probability, so next-event estimation and BSDF sampling can be weighed against
// each other directly (Veach 1997, Sec. 9.2).
//
// - Point and spot lights: delta lights with intensity color * intensity (candela), the spot
//   cone falloff of KHR_lights_punctual (the squared linear ramp in cos between the outer and
//   the inner cone angle, as the extension's reference implementation), and, when range > 0,
//   the smooth window max(0, 1 - (d/range)^4)^2 the extension suggests.
// - Directional lights: delta lights with irradiance color * intensity (lux) on a plane facing
//   them.
// - Spherical lights: uniform radiance color * intensity / (pi r^2); sampled uniformly in the
//   cone of directions under which the sphere is seen (Shirley et al. 1996; PBRT 4th ed.,
//   Sec. 12.2.2). They are not part of the Embree scene: rays find them with
//   intersect_spheres(), and shadow rays must ask spheres_occlude() as well as
//   EmbreeScene::occluded(), so that a sphere light blocks light from behind it exactly where
//   a BSDF-sampled ray would stop at it (otherwise next-event estimation and BSDF sampling
//   would integrate different functions and their MIS combination would be biased).
// - Area lights: a triangle chosen with probability proportional to its area, a point uniform
//   on it; emission is one-sided (the geometric normal's side) unless the material is
//   double-sided, and the emissive texture applies.
// - Environment: a constant one is sampled with the cosine distribution around the shading
//   normal; a lat-long one by the luminance of its texels times sin(theta) (a piecewise-
//   constant density over the image, nearest-texel lookups so that density and radiance
//   agree).
//
// Ownership: a Lights keeps a reference to the EmbreeScene (and through it the Scene), which
// must outlive it. Thread safety: immutable after construction; any thread may call any
// member.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "slf/cook/trace/bsdf.h"
#include "slf/cook/trace/embree_scene.h"

namespace slf::cook {

struct LightSample {
  glm::vec3 wi{0.0f, 0.0f, 1.0f}; // unit, world space, from the shading point towards the light
  float distance = 0.0f;          // to the sampled point; infinity for directional and environment
  // Radiance arriving along -wi; for a delta light the (intensity / d^2) or irradiance it
  // delivers to a surface facing it.
  Spectrum radiance{0.0f};
  // Solid-angle density of this direction including the light's selection probability; for a
  // delta light the selection probability alone.
  float pdf = 0.0f;
  bool delta = false;
  // The Scene::lights index of a sampled spherical light (skipped by spheres_occlude, which
  // would otherwise find the target itself at grazing angles), -1 for every other light.
  int sphere = -1;
};

class Lights {
public:
  // Throws std::invalid_argument naming the light or primitive for values the bake cannot
  // use (a negative or non-finite intensity or radius, an area light that names no primitive,
  // a lat-long environment whose pixel count does not match its size).
  explicit Lights(const EmbreeScene& geometry);

  // True when no light has positive power (sample() then always returns nullopt).
  bool empty() const { return entries_.empty(); }
  std::size_t count() const { return entries_.size(); }

  // A light sample for the point p with (unit) shading normal n, from u in [0,1)^3 (u.x selects
  // the light). nullopt when the chosen light contributes nothing here (p behind a spot's cone
  // or inside a sphere light, the back of a one-sided area light, zero radiance).
  std::optional<LightSample> sample(glm::vec3 p, glm::vec3 n, glm::vec3 u) const;

  // Density of sample(p, ...) producing the direction from p to `light_point`, a point on an
  // emissive primitive; 0 if that primitive is not an area light.
  float pdf_area(glm::vec3 p, const SurfaceHit& light_point) const;
  // Density of sample(p, n, ...) producing the environment direction wi.
  float pdf_environment(glm::vec3 n, glm::vec3 wi) const;
  // Radiance arriving from the environment along -wi (wi unit, towards the sky).
  Spectrum environment(glm::vec3 wi) const;

  struct SphereHit {
    int light = -1; // index into Scene::lights
    float t = 0.0f;
    Spectrum radiance{0.0f};
  };
  // The nearest spherical light hit in (ray.tmin, ray.tmax) from outside, or nullopt.
  std::optional<SphereHit> intersect_spheres(const Ray& ray) const;
  // Whether a spherical light other than Scene::lights[skip] blocks the ray in
  // (ray.tmin, ray.tmax), seen from outside (the convention of intersect_spheres: a sphere
  // light does not exist for a point inside it). Shadow rays call this with the
  // LightSample's `sphere`.
  bool spheres_occlude(const Ray& ray, int skip = -1) const;
  // Density of sample(p, ...) producing a direction towards spherical light `light`.
  float pdf_sphere(int light, glm::vec3 p) const;

private:
  enum class Kind { punctual, sphere, area, environment };
  struct Entry {
    Kind kind;
    int index;   // Scene::lights, Scene::area_lights, or -1 for the environment
    float power; // luminance-weighted power estimate
    int sphere = -1; // Kind::sphere: index into spheres_
  };
  // A spherical light's constants, in Scene::lights order (what every ray tests).
  struct Sphere {
    glm::vec3 centre{0.0f};
    float radius = 0.0f;
    float r2 = 0.0f;        // radius^2
    Spectrum radiance{0.0f}; // color * intensity / (pi r^2)
    int light = -1;         // Scene::lights index
  };
  struct AreaData {
    int mesh = -1, primitive = -1;
    std::vector<float> cdf; // per triangle, by area, last = 1
    float area = 0.0f;
  };

  float selection_pdf(int entry) const;
  std::optional<LightSample> sample_area(int entry, glm::vec3 p, glm::vec2 u, float u_tri) const;
  float env_texel_pdf(std::size_t texel) const;

  const EmbreeScene* geometry_;
  const Scene* scene_;
  std::vector<Entry> entries_;
  std::vector<float> cdf_;            // over entries_, last = 1
  std::vector<AreaData> areas_;       // parallel to Scene::area_lights
  std::vector<std::vector<int>> area_entry_; // [mesh][primitive] -> entries_ index or -1
  std::vector<int> sphere_entry_;     // [Scene::lights index] -> entries_ index or -1
  std::vector<Sphere> spheres_;       // the spherical lights with positive power
  int env_entry_ = -1;
  std::vector<float> env_cdf_;        // lat-long: over texels, luminance * sin(theta)
  float env_total_ = 0.0f;            // lat-long: the CDF's unnormalised total
};

} // namespace slf::cook
