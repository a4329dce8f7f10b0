// SPDX-License-Identifier: Apache-2.0
// A baked (uncompressed) surface light field of one object: three linear YCbCr planes over
// the same n sample points, plus what is needed to evaluate quality (Eq. 5's peak).
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include <glm/vec3.hpp>

#include "slf/core/hrdf_plane.h"

namespace slf {

enum class PlaneId : int { y = 0, cb = 1, cr = 2 };
inline constexpr std::array<const char*, 3> kPlaneNames{"Y", "Cb", "Cr"};

struct RawSlf {
  std::string name;
  int m1 = 0;
  int m2 = 0;
  std::size_t n = 0;
  std::array<HrdfPlane, 3> planes; // indexed by PlaneId
  // Eq. 5's l: the largest emitted radiance (luminance) of any light in the scene. No
  // reflection can exceed it, so it is a true peak (docs/metrics.md).
  float peak = 1.0f;

  HrdfPlane& plane(PlaneId p) { return planes[static_cast<int>(p)]; }
  const HrdfPlane& plane(PlaneId p) const { return planes[static_cast<int>(p)]; }

  // Linear RGB radiance of HRDF i at cell (xi1, xi2).
  glm::vec3 rgb(std::size_t i, int xi1, int xi2) const;
};

// Allocates a zeroed RawSlf of n HRDFs at m1 x m2.
RawSlf make_raw_slf(std::size_t n, int m1, int m2);

} // namespace slf
