// SPDX-License-Identifier: Apache-2.0
// based on: Walter et al. 2007 (GGX D, Eq. 33; G1, Eq. 34), Heitz 2014 (Lambda, Eq. 86; the
// height-correlated G2, Eq. 99), Schlick 1994, Ashikhmin & Shirley 2000 (the diffuse falloff).
#include "slf/cook/trace/microfacet.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace slf::cook {
namespace {
constexpr double kPi = std::numbers::pi;
} // namespace

double ggx_d(double cos_h, double alpha) {
  if (cos_h <= 0.0) return 0.0;
  const double a2 = alpha * alpha;
  const double c2 = cos_h * cos_h;
  // 1 + c2 (a2 - 1) as sin^2 + c2 a2, which keeps its precision when alpha is tiny.
  const double denom = std::max(1.0 - c2, 0.0) + c2 * a2;
  return a2 / (kPi * denom * denom);
}

double smith_lambda(double cos_t, double alpha) {
  const double c2 = cos_t * cos_t;
  const double tan2 = std::max(1.0 - c2, 0.0) / c2;
  return 0.5 * (std::sqrt(1.0 + alpha * alpha * tan2) - 1.0);
}

double smith_g1(double cos_t, double alpha) {
  if (cos_t <= 0.0) return 0.0;
  return 1.0 / (1.0 + smith_lambda(cos_t, alpha));
}

double smith_g2(double cos_i, double cos_o, double alpha) {
  if (cos_i <= 0.0 || cos_o <= 0.0) return 0.0;
  return 1.0 / (1.0 + smith_lambda(cos_i, alpha) + smith_lambda(cos_o, alpha));
}

double fresnel_schlick(double f0, double cos_d) {
  const double c = 1.0 - std::clamp(cos_d, 0.0, 1.0);
  const double c2 = c * c;
  return f0 + (1.0 - f0) * c2 * c2 * c;
}

double diffuse_falloff(double cos_t) {
  const double c = 1.0 - 0.5 * std::clamp(cos_t, 0.0, 1.0);
  const double c2 = c * c;
  return 1.0 - c2 * c2 * c;
}

} // namespace slf::cook
