// SPDX-License-Identifier: Apache-2.0
// Quality of an encoded object at each level of detail (slf/lod.h): what a streamer shows
// after reading the first ceil(T / 2^l) coefficient-rank layers of every plane. The cook
// measures --lod-levels of them and reports them, so an artist sees what each streaming step
// costs before shipping.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "slf/cook/measure/metrics.h"
#include "slf/core/encoded_plane.h"
#include "slf/core/raw_slf.h"

namespace slf::cook {

struct LodLevelMetrics {
  int level = 0;
  std::array<std::uint32_t, 3> coefficients{}; // per plane (Y, Cb, Cr): kept per HRDF, at most
  std::array<PlaneMetrics, 3> planes;          // each plane against its reference
  PlaneMetrics rgb;                            // the object as linear RGB
};

// Levels 0 .. levels - 1 of `planes` (encoded from `slf`), each plane cut to
// lod_coefficients(lod_budget(plane), level). Level 0 is the full encoding. Requires
// levels >= 1 and planes of slf's shape.
std::vector<LodLevelMetrics> measure_lod_levels(const RawSlf& slf, const std::array<EncodedPlane, 3>& planes,
                                                int levels);

} // namespace slf::cook
