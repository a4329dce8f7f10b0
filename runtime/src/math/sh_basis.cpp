// SPDX-License-Identifier: Apache-2.0
#include "slf/math/sh_basis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace slf {
namespace {

// K_l^m for all l <= kShMaxBand, 0 <= m <= l, computed once.
struct ShNormalization {
  std::array<std::array<double, kShMaxBand + 1>, kShMaxBand + 1> k{};
  ShNormalization() {
    for (int l = 0; l <= kShMaxBand; ++l) {
      for (int m = 0; m <= l; ++m) {
        double ratio = 1.0; // (l-m)! / (l+m)!
        for (int i = l - m + 1; i <= l + m; ++i) ratio /= static_cast<double>(i);
        k[l][m] = std::sqrt((2.0 * l + 1.0) / (4.0 * std::numbers::pi) * ratio);
      }
    }
  }
};

const ShNormalization& normalization() {
  static const ShNormalization table;
  return table;
}

} // namespace

void sh_eval(glm::vec3 w, std::span<double> out) {
  const std::size_t count = std::min<std::size_t>(out.size(), (kShMaxBand + 1) * (kShMaxBand + 1));
  if (count == 0) return;
  const auto& K = normalization().k;
  const double x = w.x, y = w.y, z = std::clamp(static_cast<double>(w.z), -1.0, 1.0);
  const double st = std::sqrt(std::max(0.0, 1.0 - z * z));
  // Associated Legendre P_l^m(z) by the standard stable recurrences, column by column in m,
  // up to the highest band the output needs (the decoders call this per sample).
  const int bands = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count)))) - 1;
  std::array<std::array<double, kShMaxBand + 1>, kShMaxBand + 1> P{};
  P[0][0] = 1.0;
  for (int m = 0; m <= bands; ++m) {
    if (m > 0) P[m][m] = P[m - 1][m - 1] * (2.0 * m - 1.0) * st;
    if (m + 1 <= bands) P[m + 1][m] = z * (2.0 * m + 1.0) * P[m][m];
    for (int l = m + 2; l <= bands; ++l)
      P[l][m] = ((2.0 * l - 1.0) * z * P[l - 1][m] - (l + m - 1.0) * P[l - 2][m]) / (l - m);
  }
  // cos(m phi), sin(m phi) by the angle-addition recurrence: one atan2-free pass instead of
  // a sine or cosine per basis function.
  std::array<double, kShMaxBand + 1> cm{}, sm{};
  const double rho = std::sqrt(x * x + y * y);
  const double c1 = rho > 0.0 ? x / rho : 1.0, s1 = rho > 0.0 ? y / rho : 0.0;
  cm[0] = 1.0;
  sm[0] = 0.0;
  for (int m = 1; m <= bands; ++m) {
    cm[m] = cm[m - 1] * c1 - sm[m - 1] * s1;
    sm[m] = sm[m - 1] * c1 + cm[m - 1] * s1;
  }
  std::size_t j = 0;
  for (int l = 0; l <= bands && j < count; ++l) {
    for (int m = -l; m <= l && j < count; ++m, ++j) {
      if (m == 0) {
        out[j] = K[l][0] * P[l][0];
      } else if (m > 0) {
        out[j] = std::numbers::sqrt2 * K[l][m] * cm[m] * P[l][m];
      } else {
        out[j] = std::numbers::sqrt2 * K[l][-m] * sm[-m] * P[l][-m];
      }
    }
  }
}

} // namespace slf
