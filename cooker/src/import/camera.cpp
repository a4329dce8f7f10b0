// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/import/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace slf::cook {

PinholeCamera camera_from_scene(const Scene& scene, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= scene.cameras.size())
    throw std::invalid_argument(fmt::format("camera {} does not exist: the scene has {} camera(s)", index,
                                            scene.cameras.size()));
  const Camera& c = scene.cameras[static_cast<std::size_t>(index)];
  if (c.orthographic)
    throw std::invalid_argument(fmt::format("camera {} ('{}') is orthographic; only perspective cameras render", index, c.name));
  PinholeCamera p;
  p.position = c.position();
  p.look_at = c.position() + c.forward();
  p.up = c.up();
  p.vertical_fov = c.yfov;
  return p;
}

PinholeCamera framing_camera(glm::vec3 lo, glm::vec3 hi, float vertical_fov) {
  PinholeCamera p;
  p.vertical_fov = vertical_fov;
  if (!(lo.x <= hi.x)) return p; // empty scene: the default view
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
  // Far enough that the bounding sphere fits the vertical field of view.
  const float distance = radius / std::sin(0.5f * vertical_fov);
  p.look_at = centre;
  p.position = centre + distance * glm::normalize(glm::vec3(1.0f, 0.8f, 1.6f));
  return p;
}

PinholeCamera choose_camera(const Scene& scene, const std::optional<PinholeCamera>& view, std::optional<int> camera,
                            glm::vec3 bounds_lo, glm::vec3 bounds_hi) {
  if (view) return *view;
  if (camera) return camera_from_scene(scene, *camera);
  if (!scene.cameras.empty() && !scene.cameras.front().orthographic) return camera_from_scene(scene, 0);
  return framing_camera(bounds_lo, bounds_hi);
}

std::optional<glm::vec3> parse_point(std::string_view text) {
  const std::string s(text);
  glm::vec3 p;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%f,%f,%f%c", &p.x, &p.y, &p.z, &tail) != 3) return std::nullopt;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return std::nullopt;
  return p;
}

} // namespace slf::cook
