// SPDX-License-Identifier: Apache-2.0
// The SLF bake: for every sample point of an object and every one of the m1 x m2 HRDF
// direction cells, the outgoing radiance averaged over the cell's solid angle, stored as
// linear YCbCr planes in a RawSlf (DESIGN.md: place -> bake -> RawSlf).
//
// Two estimators (docs/bake.md, "The SLF bake", gives the equations):
// - per_direction: for each cell, S stratified outgoing directions, each estimated with
//   PathTracer::outgoing_radiance (the straightforward estimator; every direction pays for
//   its own paths).
// - shared_incident: the incident field at a point does not depend on the outgoing direction,
//   so N incident samples (cosine hemisphere + next-event light samples) are traced once per
//   point and reused, with the BSDF applied, by every outgoing direction; BSDF samples guided
//   by the outgoing directions of every cell cover sharp specular lobes and are pooled with
//   them, so every direction reuses them too (delta lobes keep their own samples). The
//   strategies are combined by multiple importance sampling with the balance heuristic over
//   all of them (Veach 1997, Sec. 9.2.2), so the estimate stays unbiased.
//
// Frames: cell (xi1, xi2) is concentric_map.h's cell in SurfaceHit::frame() of the sample
// point (the interpolated normal and tangent, no normal map), as the runtime decodes it. The
// BSDF is evaluated in the material's shading frame (normal map included) as the path tracer
// does. Directions of the HRDF hemisphere below the geometric surface (dot(w_o, geometric
// normal) <= 0, possible where the interpolated normal differs from the face normal) can never
// see this side of the surface; they are given the value of w_o mirrored at the geometric
// tangent plane, which is on the visible side and continuous with the cells next to it, so
// filtering across the horizon sees no black seam.
//
// Determinism: point i draws every random number from Rng(derive_seed(seed, i)) in a fixed
// order, and writes only its own HRDFs, so the RawSlf is bit-identical for any thread count.
//
// Thread safety: bake_slf may run on any thread; it runs its own TBB arena. The EmbreeScene,
// Lights and ObjectSamples are only read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>

#include "slf/cook/common/progress.h"
#include "slf/cook/trace/embree_scene.h"
#include "slf/cook/trace/lights.h"
#include "slf/cook/place/sample_points.h"
#include "slf/core/raw_slf.h"

namespace slf::cook {

enum class BakeMode {
  shared_incident, // incident field traced once per point, BSDF-guided samples per direction
  per_direction,   // PathTracer::outgoing_radiance for every outgoing direction
};

struct BakeParams {
  int m1 = 32; // HRDF rows (concentric_map.h), >= 1
  int m2 = 16; // HRDF columns, >= 1
  // Outgoing directions per cell: a cell_strata x cell_strata jittered grid inside the cell
  // (both modes), >= 1.
  int cell_strata = 2;
  BakeMode mode = BakeMode::shared_incident;
  // per_direction: paths per outgoing direction, >= 1.
  int direction_paths = 4;
  // shared_incident: incident samples per point (cosine + light), >= 1; light_fraction of them
  // (rounded down) are light samples when the scene has lights, the rest cosine samples.
  int incident_samples = 256;
  float light_fraction = 0.5f; // in [0, 1]
  // shared_incident: BSDF samples per direction cell, >= 0, each guided by one of the cell's
  // cell_strata^2 outgoing directions (chosen uniformly) and pooled with the incident samples,
  // so every direction of the point reuses every guided sample (docs/bake.md); at least 1 is
  // taken where the BSDF has a delta lobe (only these samples can find it). 0 together with
  // light_fraction 1 is rejected: no strategy would sample indirect light.
  int guided_samples = 1;
  int max_bounces = 16;       // reflections per path, counting the one at the sample point, >= 0
  std::uint64_t seed = 1;
  int threads = 0;            // worker threads; 0 = TBB's default (all cores)
};

// The bake's Progress (common/progress.h): stage "bake", `done` of `total` points finished.
// Called after every finished point, possibly from a worker thread, but never from two threads
// at once (a lock serialises the calls) and with non-decreasing `done`; unless the bake is
// cancelled the last call has done == total. Return false to cancel: no new point starts, and
// bake_slf throws Cancelled("bake", done, total) once the running points have finished (a
// false from the call that reports the last point changes nothing: the bake is complete). It
// should be cheap: workers wait for the lock while it runs.

// Eq. 5's peak l (DESIGN.md): the largest emitted luminance (BT.709) of any light of the scene
// that has a radiance: spherical lights (color * intensity / (pi r^2)), area lights (emission
// times the brightest texel of an emissive texture) and the environment (constant colour, or
// the brightest lat-long texel times the scale). Delta lights (point, spot, directional)
// have no finite radiance and are left out; 0 when no light has one.
float light_peak_luminance(const Scene& scene);

// What a bake traced, for benchmarks: the rays through EmbreeScene::intersect and ::occluded
// (spherical lights are tested analytically and not counted), and the wall time.
struct BakeStats {
  std::uint64_t intersect_rays = 0;
  std::uint64_t occluded_rays = 0;
  double seconds = 0.0;
};

// Bakes the HRDFs of `samples` (HRDF i belongs to samples.points[i]) at params.m1 x m2.
// RawSlf::name = samples.name; RawSlf::peak = light_peak_luminance(scene), or, when that is
// 0 (only delta lights), the largest baked Y value (1 if that is not positive either).
// Throws std::invalid_argument for parameters outside their documented ranges or a sample
// point that names no triangle of samples.mesh (with the point's index), Cancelled when
// `progress` returned false, and passes on what the path tracer throws. `lights` must have
// been built from `geometry`. When `stats` is given it receives the ray counts (summed per
// point, so they do not depend on the thread count) and the time.
RawSlf bake_slf(const EmbreeScene& geometry, const Lights& lights, const ObjectSamples& samples,
                const BakeParams& params, const Progress& progress = {}, BakeStats* stats = nullptr);

} // namespace slf::cook
