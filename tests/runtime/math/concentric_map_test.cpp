// SPDX-License-Identifier: Apache-2.0
#include "slf/math/concentric_map.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace slf {
namespace {

TEST(ConcentricMap, SquareDiskRoundTrip) {
  for (int i = 0; i <= 64; ++i) {
    for (int j = 0; j <= 64; ++j) {
      const glm::vec2 u{i / 64.0f, j / 64.0f};
      const glm::vec2 d = square_to_disk(u);
      EXPECT_LE(glm::length(d), 1.0f + 1e-6f);
      const glm::vec2 back = disk_to_square(d);
      EXPECT_NEAR(back.x, u.x, 2e-6f) << i << "," << j;
      EXPECT_NEAR(back.y, u.y, 2e-6f) << i << "," << j;
    }
  }
}

TEST(ConcentricMap, HemisphereRoundTripAndUnitLength) {
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) {
      const glm::vec2 u{(i + 0.5f) / 50.0f, (j + 0.5f) / 50.0f};
      const glm::vec3 w = square_to_hemisphere(u);
      EXPECT_NEAR(glm::length(w), 1.0f, 1e-6f);
      EXPECT_GE(w.z, 0.0f);
      const glm::vec2 back = hemisphere_to_square(w);
      EXPECT_NEAR(back.x, u.x, 1e-5f);
      EXPECT_NEAR(back.y, u.y, 1e-5f);
    }
  }
}

TEST(ConcentricMap, SpecialPoints) {
  const glm::vec3 pole = square_to_hemisphere({0.5f, 0.5f});
  EXPECT_NEAR(pole.z, 1.0f, 1e-7f);
  // Square corners and edges land on the horizon.
  for (glm::vec2 u : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1), glm::vec2(1, 1), glm::vec2(0.5f, 0)})
    EXPECT_NEAR(square_to_hemisphere(u).z, 0.0f, 1e-6f);
  // Degenerate inputs stay valid.
  EXPECT_EQ(hemisphere_to_square({0, 0, 0}), glm::vec2(0.5f, 0.5f));
  const glm::vec2 below = hemisphere_to_square(glm::normalize(glm::vec3(0.3f, 0.1f, -0.5f)));
  EXPECT_GE(below.x, 0.0f);
  EXPECT_LE(below.x, 1.0f);
}

// Each cell's solid angle, measured numerically: count how many of a large, uniform set of
// hemisphere directions land in each cell. An equal-area map gives every cell 2 pi / (m1 m2).
TEST(ConcentricMap, CellsHaveEqualSolidAngle) {
  const int m1 = 32, m2 = 16;
  std::vector<double> hits(m1 * m2, 0.0);
  // A Fibonacci lattice on the hemisphere: uniform in z (hence in solid angle, Archimedes)
  // with golden-angle azimuths, so it does not alias with the cell boundaries.
  const int count = 2'000'000;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = (i + 0.5) / count;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = golden * i;
    const glm::ivec2 c = direction_to_cell(m1, m2, glm::vec3(r * std::cos(phi), r * std::sin(phi), z));
    hits[c.x * m2 + c.y] += 1.0;
  }
  const double expected = static_cast<double>(count) / (m1 * m2);
  for (int c = 0; c < m1 * m2; ++c) EXPECT_NEAR(hits[c] / expected, 1.0, 0.01) << "cell " << c;
}

// The same property by the Jacobian: the area of the hemisphere patch spanned by a small
// square step is 2 pi times the step's area. The concentric map is only C0 across the
// square's diagonals (where its wedges meet), so steps that straddle one are skipped.
TEST(ConcentricMap, JacobianIsConstant) {
  const float h = 1e-3f;
  const auto wedge = [](glm::vec2 u) { return std::abs(2 * u.x - 1) > std::abs(2 * u.y - 1); };
  int checked = 0;
  for (int i = 1; i < 20; ++i) {
    for (int j = 1; j < 20; ++j) {
      const glm::vec2 u{i / 20.0f + 0.013f, j / 20.0f + 0.007f};
      // Central differences: the map's curvature grows near the pole, where one-sided
      // differences would be off by O(h / r).
      const glm::vec2 ex{h, 0}, ey{0, h};
      bool straddles = false;
      for (glm::vec2 q : {u + ex, u - ex, u + ey, u - ey}) straddles |= wedge(q) != wedge(u);
      if (straddles) continue;
      const glm::vec3 du = 0.5f * (square_to_hemisphere(u + ex) - square_to_hemisphere(u - ex));
      const glm::vec3 dv = 0.5f * (square_to_hemisphere(u + ey) - square_to_hemisphere(u - ey));
      const double area = glm::length(glm::cross(du, dv));
      EXPECT_NEAR(area / (h * h), 2.0 * std::numbers::pi, 0.05) << u.x << "," << u.y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(ConcentricMap, CellDirectionMapsBackToItsCell) {
  for (const auto& [m1, m2] : {std::pair{32, 16}, std::pair{8, 8}, std::pair{16, 8}}) {
    for (int a = 0; a < m1; ++a)
      for (int b = 0; b < m2; ++b) {
        EXPECT_EQ(direction_to_cell(m1, m2, cell_direction(m1, m2, a, b)), glm::ivec2(a, b));
        EXPECT_EQ(direction_to_cell(m1, m2, cell_direction(m1, m2, a, b, {0.1f, 0.9f})), glm::ivec2(a, b));
      }
  }
}

} // namespace
} // namespace slf
