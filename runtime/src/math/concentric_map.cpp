// SPDX-License-Identifier: Apache-2.0
#include "slf/math/concentric_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace slf {
namespace {
constexpr float kQuarterPi = std::numbers::pi_v<float> / 4.0f;
constexpr float kPi = std::numbers::pi_v<float>;
} // namespace

glm::vec2 square_to_disk(glm::vec2 u) {
  const float a = 2.0f * std::clamp(u.x, 0.0f, 1.0f) - 1.0f;
  const float b = 2.0f * std::clamp(u.y, 0.0f, 1.0f) - 1.0f;
  if (a == 0.0f && b == 0.0f) return {0.0f, 0.0f};
  float r, phi;
  if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = kQuarterPi * (b / a);
  } else {
    r = b;
    phi = 2.0f * kQuarterPi - kQuarterPi * (a / b);
  }
  return {r * std::cos(phi), r * std::sin(phi)};
}

glm::vec2 disk_to_square(glm::vec2 d) {
  const float r = std::min(std::sqrt(d.x * d.x + d.y * d.y), 1.0f);
  if (r == 0.0f) return {0.5f, 0.5f};
  float phi = std::atan2(d.y, d.x);
  if (phi < -kQuarterPi) phi += 2.0f * kPi;
  float a, b;
  if (phi < kQuarterPi) { // right wedge: r = a
    a = r;
    b = phi * a / kQuarterPi;
  } else if (phi < 3.0f * kQuarterPi) { // top wedge: r = b
    b = r;
    a = -(phi - 2.0f * kQuarterPi) * b / kQuarterPi;
  } else if (phi < 5.0f * kQuarterPi) { // left wedge: r = -a
    a = -r;
    b = (phi - kPi) * a / kQuarterPi;
  } else { // bottom wedge: r = -b
    b = -r;
    a = -(phi - 6.0f * kQuarterPi) * b / kQuarterPi;
  }
  return {std::clamp(0.5f * (a + 1.0f), 0.0f, 1.0f), std::clamp(0.5f * (b + 1.0f), 0.0f, 1.0f)};
}

glm::vec3 square_to_hemisphere(glm::vec2 u) {
  const glm::vec2 d = square_to_disk(u);
  const float r2 = std::min(d.x * d.x + d.y * d.y, 1.0f);
  const float s = std::sqrt(2.0f - r2);
  return glm::normalize(glm::vec3(d.x * s, d.y * s, 1.0f - r2));
}

glm::vec2 hemisphere_to_square(glm::vec3 w) {
  const float len = glm::length(w);
  if (!(len > 0.0f)) return {0.5f, 0.5f};
  w /= len;
  const float z = std::clamp(std::abs(w.z), 0.0f, 1.0f);
  // r^2 = 1 - z and |xy| = r * sqrt(2 - r^2) = r * sqrt(1 + z); invert the scale.
  const float s = 1.0f / std::sqrt(1.0f + z);
  return disk_to_square({w.x * s, w.y * s});
}

glm::vec3 cell_direction(int m1, int m2, int xi1, int xi2) {
  return cell_direction(m1, m2, xi1, xi2, {0.5f, 0.5f});
}

glm::vec3 cell_direction(int m1, int m2, int xi1, int xi2, glm::vec2 s) {
  const glm::vec2 u{(static_cast<float>(xi1) + s.x) / static_cast<float>(m1),
                    (static_cast<float>(xi2) + s.y) / static_cast<float>(m2)};
  return square_to_hemisphere(u);
}

glm::ivec2 direction_to_cell(int m1, int m2, glm::vec3 w) {
  const glm::vec2 u = hemisphere_to_square(w);
  return {std::clamp(static_cast<int>(u.x * static_cast<float>(m1)), 0, m1 - 1),
          std::clamp(static_cast<int>(u.y * static_cast<float>(m2)), 0, m2 - 1)};
}

} // namespace slf
