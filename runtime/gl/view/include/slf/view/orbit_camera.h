// SPDX-License-Identifier: Apache-2.0
// The orbit camera of slf-view and the editor: a target, a distance, yaw and pitch (radians;
// pitch kept inside (-pi/2, pi/2) by its users), y up, as the PinholeCamera the renderers take.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "slf/cook/import/camera.h"

namespace slf::view {

struct OrbitCamera {
  glm::vec3 target{0.0f};
  float distance = 5.0f, yaw = 0.0f, pitch = 0.3f, fov = 0.785f; // fov: vertical, radians

  cook::PinholeCamera camera() const {
    cook::PinholeCamera c;
    c.look_at = target;
    c.position = target + distance * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
    c.vertical_fov = fov;
    return c;
  }
  // The orbit that sees what `c` sees (its up vector taken as y).
  static OrbitCamera from(const cook::PinholeCamera& c) {
    OrbitCamera o;
    o.target = c.look_at;
    const glm::vec3 d = c.position - c.look_at;
    o.distance = std::max(glm::length(d), 1e-3f);
    o.pitch = std::asin(std::clamp(d.y / o.distance, -1.0f, 1.0f));
    o.yaw = std::atan2(d.x, d.z);
    o.fov = c.vertical_fov;
    return o;
  }
};

} // namespace slf::view
