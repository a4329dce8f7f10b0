// SPDX-License-Identifier: Apache-2.0
// The two per-point HRDF estimators of the SLF bake (slf_bake.h; equations in docs/bake.md,
// "The SLF bake"). Internal to cooker/src/slfbake.
#pragma once

#include <span>

#include "slf/cook/trace/path_tracer.h"
#include "slf/cook/bake/slf_bake.h"

namespace slf::cook::detail {

// What a point estimator reads. `tracer` has the bake's max_bounces (paths that start at the
// sample point); `inner` one reflection fewer (paths that start at the surface an incident ray
// hits), so both modes estimate the radiance of paths of the same length.
struct PointBakeContext {
  const EmbreeScene* geometry = nullptr;
  const Lights* lights = nullptr;
  const PathTracer* tracer = nullptr;
  const PathTracer* inner = nullptr;
  const BakeParams* params = nullptr;
};

// Both write the m1 * m2 cell averages of linear RGB outgoing radiance at `hit` into `cells`
// (row-major, alpha = xi2 + xi1 * m2), drawing all random numbers from `rng` in a fixed order.
// Precondition: cells.size() == m1 * m2 and the parameters were validated.
void bake_point_per_direction(const PointBakeContext& ctx, const SurfaceHit& hit, Rng& rng, std::span<Spectrum> cells);
void bake_point_shared_incident(const PointBakeContext& ctx, const SurfaceHit& hit, Rng& rng,
                                std::span<Spectrum> cells);

} // namespace slf::cook::detail
