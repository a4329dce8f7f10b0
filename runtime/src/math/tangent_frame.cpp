// SPDX-License-Identifier: Apache-2.0
#include "slf/math/tangent_frame.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace slf {

glm::vec3 TangentFrame::to_local(glm::vec3 w) const {
  return {glm::dot(w, t), glm::dot(w, b), glm::dot(w, n)};
}

glm::vec3 TangentFrame::to_world(glm::vec3 w) const { return w.x * t + w.y * b + w.z * n; }

TangentFrame frame_from_normal(glm::vec3 normal) {
  const glm::vec3 n = glm::normalize(normal);
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  TangentFrame f;
  f.n = n;
  f.t = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
  f.b = {b, sign + n.y * n.y * a, -n.y};
  return f;
}

TangentFrame frame_from_normal_tangent(glm::vec3 normal, glm::vec4 tangent) {
  const glm::vec3 n = glm::normalize(normal);
  const glm::vec3 t0 = glm::vec3(tangent);
  const glm::vec3 t1 = t0 - n * glm::dot(n, t0);
  const float len = glm::length(t1);
  if (!(len > 1e-6f * std::max(glm::length(t0), 1e-30f))) return frame_from_normal(n);
  TangentFrame f;
  f.n = n;
  f.t = t1 / len;
  f.b = glm::cross(n, f.t) * (tangent.w < 0.0f ? -1.0f : 1.0f);
  return f;
}

} // namespace slf
