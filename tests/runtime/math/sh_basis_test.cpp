// SPDX-License-Identifier: Apache-2.0
// Tests of the real SH basis (sh_basis.h) against its defining properties: orthonormality over
// the sphere, the closed forms of bands 0-3 (as tabulated in Sloan 2008, "Stupid Spherical
// Harmonics Tricks", Appendix A2, but without the Condon-Shortley sign, as sh_basis.h
// defines: every closed form below has a positive constant), the addition theorem for every
// band up to kShMaxBand, and parity.
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "slf/math/concentric_map.h"
#include "slf/math/sh_basis.h"

namespace {

constexpr std::size_t kAll = (slf::kShMaxBand + 1) * (slf::kShMaxBand + 1);
constexpr double kPi = std::numbers::pi;

// Unit directions over the whole sphere, seeded, plus the poles and the axes (where phi is
// undefined or the Legendre factor vanishes).
std::vector<glm::vec3> test_directions() {
  std::vector<glm::vec3> dirs = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  std::mt19937 gen(20130415u);
  std::normal_distribution<float> normal;
  while (dirs.size() < 70) {
    const glm::vec3 v{normal(gen), normal(gen), normal(gen)};
    if (glm::length(v) > 1e-3f) dirs.push_back(glm::normalize(v));
  }
  return dirs;
}

std::vector<double> eval(glm::vec3 w, std::size_t count) {
  std::vector<double> out(count);
  slf::sh_eval(w, out);
  return out;
}

// Integral over the sphere of Y_i Y_j by the midpoint rule on an n x n equal-area grid of
// each hemisphere (square_to_hemisphere and its mirror z -> -z): every point carries the
// same weight 2 pi / n^2 (concentric_map.h).
TEST(ShBasis, OrthonormalOverTheSphere) {
  constexpr std::size_t kCount = 36; // bands 0-5
  constexpr int kN = 200;
  std::vector<double> gram(kCount * kCount, 0.0);
  std::array<double, kCount> y{};
  const double weight = 2.0 * kPi / (kN * kN);
  for (int a = 0; a < kN; ++a) {
    for (int b = 0; b < kN; ++b) {
      const glm::vec2 u{(static_cast<float>(a) + 0.5f) / kN, (static_cast<float>(b) + 0.5f) / kN};
      const glm::vec3 upper = slf::square_to_hemisphere(u);
      for (const glm::vec3 w : {upper, glm::vec3(upper.x, upper.y, -upper.z)}) {
        slf::sh_eval(w, y);
        for (std::size_t i = 0; i < kCount; ++i)
          for (std::size_t j = 0; j <= i; ++j) gram[i * kCount + j] += weight * y[i] * y[j];
      }
    }
  }
  for (std::size_t i = 0; i < kCount; ++i)
    for (std::size_t j = 0; j <= i; ++j)
      EXPECT_NEAR(gram[i * kCount + j], i == j ? 1.0 : 0.0, 1e-3) << "Y_" << i << " . Y_" << j;
}

TEST(ShBasis, MatchesClosedFormsOfBands0To2) {
  // The constants: sqrt(1/4pi), sqrt(3/4pi), sqrt(15/4pi), sqrt(5/16pi), sqrt(15/16pi).
  const double c0 = std::sqrt(1.0 / (4.0 * kPi)), c1 = std::sqrt(3.0 / (4.0 * kPi));
  const double c2 = std::sqrt(15.0 / (4.0 * kPi)), c20 = std::sqrt(5.0 / (16.0 * kPi));
  const double c22 = std::sqrt(15.0 / (16.0 * kPi));
  EXPECT_NEAR(c0, 0.282095, 1e-6);
  EXPECT_NEAR(c1, 0.488603, 1e-6);
  EXPECT_NEAR(c2, 1.092548, 1e-6);
  EXPECT_NEAR(c20, 0.315392, 1e-6);
  EXPECT_NEAR(c22, 0.546274, 1e-6);
  for (const glm::vec3 w : test_directions()) {
    const double x = w.x, y = w.y, z = w.z;
    const std::array<double, 9> expected = {
        c0,     c1 * y, c1 * z, c1 * x, c2 * x * y, c2 * y * z, c20 * (3.0 * z * z - 1.0), c2 * x * z,
        c22 * (x * x - y * y)};
    const std::vector<double> got = eval(w, expected.size());
    for (std::size_t j = 0; j < expected.size(); ++j)
      EXPECT_NEAR(got[j], expected[j], 1e-6) << "j = " << j << " at (" << x << ", " << y << ", " << z << ")";
  }
}

// Band 3 exercises the three-term recurrence (l = m + 2) and the m = 3 seed.
TEST(ShBasis, MatchesClosedFormsOfBand3) {
  const double a = std::sqrt(35.0 / (32.0 * kPi)), b = std::sqrt(105.0 / (4.0 * kPi));
  const double c = std::sqrt(21.0 / (32.0 * kPi)), d = std::sqrt(7.0 / (16.0 * kPi));
  const double e = std::sqrt(105.0 / (16.0 * kPi));
  for (const glm::vec3 w : test_directions()) {
    const double x = w.x, y = w.y, z = w.z;
    const std::array<double, 7> expected = {a * y * (3.0 * x * x - y * y),
                                            b * x * y * z,
                                            c * y * (5.0 * z * z - 1.0),
                                            d * z * (5.0 * z * z - 3.0),
                                            c * x * (5.0 * z * z - 1.0),
                                            e * z * (x * x - y * y),
                                            a * x * (x * x - 3.0 * y * y)};
    const std::vector<double> got = eval(w, 16);
    for (std::size_t m = 0; m < expected.size(); ++m)
      EXPECT_NEAR(got[9 + m], expected[m], 1e-6) << "m = " << static_cast<int>(m) - 3;
  }
}

// Addition theorem: sum_m Y_lm(w)^2 = (2l+1) / (4 pi) for every direction and band. It checks
// the normalization and the Legendre recurrences of the bands that the quadrature above does
// not reach.
TEST(ShBasis, BandEnergyIsRotationInvariantUpToMaxBand) {
  for (const glm::vec3 w : test_directions()) {
    const std::vector<double> y = eval(w, kAll);
    for (int l = 0; l <= slf::kShMaxBand; ++l) {
      double sum = 0.0;
      for (int m = -l; m <= l; ++m) sum += y[static_cast<std::size_t>(l * (l + 1) + m)] * y[static_cast<std::size_t>(l * (l + 1) + m)];
      EXPECT_NEAR(sum, (2.0 * l + 1.0) / (4.0 * kPi), 1e-9 * (2.0 * l + 1.0)) << "band " << l;
    }
  }
}

// A short output span gets exactly the first out.size() functions, as the decoder relies on.
TEST(ShBasis, PrefixMatchesFullEvaluation) {
  for (const glm::vec3 w : test_directions()) {
    const std::vector<double> full = eval(w, kAll);
    for (const std::size_t count : {std::size_t{1}, std::size_t{5}, std::size_t{64}, std::size_t{200}}) {
      const std::vector<double> part = eval(w, count);
      for (std::size_t j = 0; j < count; ++j) EXPECT_EQ(part[j], full[j]) << "count " << count << ", j " << j;
    }
  }
}

// Parity: Y_lm(-w) = (-1)^l Y_lm(w), which the codec's hemisphere reasoning depends on
// (even and odd bands are the mirror-symmetric and antisymmetric halves).
TEST(ShBasis, ParityUnderInversion) {
  for (const glm::vec3 w : test_directions()) {
    const std::vector<double> pos = eval(w, kAll);
    const std::vector<double> neg = eval(-w, kAll);
    for (std::size_t j = 0; j < kAll; ++j) {
      const int l = static_cast<int>(std::sqrt(static_cast<double>(j)));
      const double sign = l % 2 == 0 ? 1.0 : -1.0;
      EXPECT_NEAR(neg[j], sign * pos[j], 1e-9 * (1.0 + std::abs(pos[j]))) << "j = " << j;
    }
  }
}

} // namespace
