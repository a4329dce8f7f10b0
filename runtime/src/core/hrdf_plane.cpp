// SPDX-License-Identifier: Apache-2.0
#include "slf/core/hrdf_plane.h"

#include <stdexcept>
#include <string>

namespace slf {

HrdfPlane downsample_2x(const HrdfPlane& plane) {
  if (plane.m1 % 2 != 0 || plane.m2 % 2 != 0) {
    throw std::invalid_argument("downsample_2x: angular resolution " + std::to_string(plane.m1) +
                                "x" + std::to_string(plane.m2) + " is not even");
  }
  HrdfPlane out(plane.n, plane.m1 / 2, plane.m2 / 2);
  for (std::size_t i = 0; i < plane.n; ++i) {
    for (int r = 0; r < out.m1; ++r) {
      for (int c = 0; c < out.m2; ++c) {
        out.at(i, r, c) = 0.25f * (plane.at(i, 2 * r, 2 * c) + plane.at(i, 2 * r + 1, 2 * c) +
                                   plane.at(i, 2 * r, 2 * c + 1) + plane.at(i, 2 * r + 1, 2 * c + 1));
      }
    }
  }
  return out;
}

} // namespace slf
