// SPDX-License-Identifier: Apache-2.0
// One plane (Y, Cb or Cr) of a sampled surface light field: n HRDF matrices of m1 x m2
// values (the paper's H_i, Section 1), stored contiguously, each row-major (Eq. 3's
// alpha = xi2 + xi1 * m2).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace slf {

struct HrdfPlane {
  int m1 = 0;
  int m2 = 0;
  std::size_t n = 0;
  std::vector<float> values; // n * m1 * m2

  HrdfPlane() = default;
  HrdfPlane(std::size_t count, int rows, int cols)
      : m1(rows), m2(cols), n(count), values(count * static_cast<std::size_t>(rows * cols), 0.0f) {}

  std::size_t hrdf_size() const { return static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2); }
  std::span<float> hrdf(std::size_t i) { return {values.data() + i * hrdf_size(), hrdf_size()}; }
  std::span<const float> hrdf(std::size_t i) const {
    return {values.data() + i * hrdf_size(), hrdf_size()};
  }
  float& at(std::size_t i, int xi1, int xi2) {
    return values[i * hrdf_size() + static_cast<std::size_t>(xi1 * m2 + xi2)];
  }
  float at(std::size_t i, int xi1, int xi2) const {
    return values[i * hrdf_size() + static_cast<std::size_t>(xi1 * m2 + xi2)];
  }
};

// Halves the angular resolution by averaging 2x2 cells. Cells have equal solid angle, so the
// average is the exact mean radiance over the merged cell. Requires even m1 and m2.
HrdfPlane downsample_2x(const HrdfPlane& plane);

} // namespace slf
