// SPDX-License-Identifier: Apache-2.0
// Unidirectional path tracing with next-event estimation and multiple importance sampling:
// the estimator behind the SLF bake (outgoing radiance at a sample point) and the reference
// renderer (radiance along a camera ray).
//
// At every surface vertex the estimator adds the emitted radiance (for a vertex reached by
// BSDF sampling, weighted against light sampling by the power heuristic, Veach 1997,
// Eq. 9.13), one light sample (next-event estimation, weighted the same way; delta lights and
// delta BSDF lobes take weight 1), then continues along one BSDF sample. Russian roulette
// (survival probability min(0.95, max throughput component), Arvo & Kirk 1990) starts after
// `russian_roulette_bounces` reflections; no path has more than `max_bounces` reflections, so
// the estimate is unbiased for the radiance of paths up to that length. Surfaces reflect from
// both sides (the shading frame turns to the side of w_o); emission is one-sided (the side
// the geometric normal points to) unless the material is double-sided; a shading normal that
// puts w_o or w_i on the other side of the geometric surface than the geometric normal says
// gives no reflection (it would leak light).
//
// Randomness: every number comes from the caller's Rng in a fixed order, so a seeded Rng
// gives the same result on every run and thread count (random.h).
//
// Ownership: a PathTracer keeps references to the EmbreeScene and Lights (and through them the
// Scene), which must outlive it. Thread safety: const members may run on any number of
// threads at once, each with its own Rng.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "slf/cook/trace/bsdf.h"
#include "slf/cook/trace/embree_scene.h"
#include "slf/cook/trace/lights.h"
#include "slf/cook/common/random.h"

namespace slf::cook {

struct PathTracerSettings {
  int max_bounces = 16;             // reflections per path, >= 0 (0 = emission only)
  int russian_roulette_bounces = 3; // reflections before Russian roulette starts, >= 0
};

// The BSDF and frame of a surface point as seen from direction w_o.
struct ShadingPoint {
  TangentFrame frame;        // shading frame, n on the side of w_o
  glm::vec3 geometric_normal{0.0f, 0.0f, 1.0f}; // unit, on the side of w_o
  Bsdf bsdf;
  Spectrum emitted{0.0f};    // radiance emitted towards w_o
};

class PathTracer {
public:
  // Throws std::invalid_argument for negative settings.
  PathTracer(const EmbreeScene& geometry, const Lights& lights, PathTracerSettings settings = {});

  // Radiance arriving at ray.origin along -ray.direction (ray.direction unit): one path
  // sample, including light emitted by whatever the ray hits first.
  Spectrum radiance(const Ray& ray, Rng& rng) const;

  // L_o(x, w_o) = L_e(x, w_o) + reflected radiance at `hit` towards the unit world direction
  // w_o, averaged over `samples` (>= 1) paths; L_e is exact, not sampled. This is what the
  // SLF bake stores per sample point and direction.
  Spectrum outgoing_radiance(const SurfaceHit& hit, glm::vec3 w_o, Rng& rng, int samples) const;

  // The same with the first vertex's shading point given: `sp` must be shading_point(hit, w_o)
  // (it depends on w_o only through the side of the geometric surface w_o is on, so a caller
  // evaluating many w_o on one side builds it once). Bit-identical to the call above.
  Spectrum outgoing_radiance(const SurfaceHit& hit, const ShadingPoint& sp, glm::vec3 w_o, Rng& rng,
                             int samples) const;

  // The material of `hit` as seen from w_o (unit, world).
  ShadingPoint shading_point(const SurfaceHit& hit, glm::vec3 w_o) const;

  const PathTracerSettings& settings() const { return settings_; }

private:
  // A path vertex's shading point without copies: the Bsdf is the material cache's where the
  // material is constant (else `own`).
  struct Vertex {
    TangentFrame frame;
    glm::vec3 geometric_normal{0.0f, 0.0f, 1.0f};
    const Bsdf* bsdf = nullptr;
    Spectrum emitted{0.0f};
    Bsdf own;
  };
  // shading_point(hit, w_o) into `v` (the same values).
  void shade(const SurfaceHit& hit, glm::vec3 w_o, Vertex& v) const;

  // Reflected radiance (not emission) at `hit` towards w_o along one path; `sp` is
  // shading_point(hit, w_o).
  Spectrum reflected(const SurfaceHit& hit, glm::vec3 w_o, const Vertex& sp, Rng& rng) const;

  const EmbreeScene* geometry_;
  const Lights* lights_;
  PathTracerSettings settings_;
  // Per material: whether it reads no texture (then its Bsdf and emission do not depend on the
  // hit's UVs, only on COLOR_0), and those values for COLOR_0 = 1, evaluated once.
  struct MaterialCache {
    bool constant = false;
    Bsdf bsdf;
    Spectrum emitted{0.0f};
  };
  std::vector<MaterialCache> materials_;
};

// Veach's power heuristic with exponent 2 for a sample drawn with density pa against pb.
float power_heuristic(float pa, float pb);

} // namespace slf::cook
