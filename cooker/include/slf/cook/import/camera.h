// SPDX-License-Identifier: Apache-2.0
// The pinhole camera every view of a scene shares: the path-traced reference (slf-render), the
// GL viewer (slf-view) and the editor, so that their images can be compared pixel by pixel.
// Conventions: right-handed look-at, `up` roughly up, vertical field of view in radians; image
// row 0 is the top row, pixel (x, y) covers [x, x+1) x [y, y+1) of a width x height raster.
#pragma once

#include <optional>
#include <string_view>

#include <glm/vec3.hpp>

#include "slf/cook/import/scene.h"

namespace slf::cook {

struct PinholeCamera {
  glm::vec3 position{0.0f, 0.0f, 5.0f};
  glm::vec3 look_at{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float vertical_fov = 0.7853982f; // radians
};

// The scene's glTF camera `index` (perspective only; its yfov, position and orientation).
// Throws std::invalid_argument naming the index when it does not exist or is orthographic.
PinholeCamera camera_from_scene(const Scene& scene, int index);
// A camera that frames the scene's bounds from the front-right-above diagonal (+x, +y, +z),
// for scenes without cameras.
PinholeCamera framing_camera(glm::vec3 bounds_lo, glm::vec3 bounds_hi, float vertical_fov = 0.7853982f);

// The view every tool picks the same way (slf-render, slf-view, slf-gpu-bench): `view` when
// set; else the scene's glTF camera `camera` when set; else the scene's first camera if it is
// perspective; else framing_camera of the bounds. Throws std::invalid_argument as
// camera_from_scene does.
PinholeCamera choose_camera(const Scene& scene, const std::optional<PinholeCamera>& view, std::optional<int> camera,
                            glm::vec3 bounds_lo, glm::vec3 bounds_hi);

// "x,y,z" (a --look-from or --look-at value) as a point; nullopt when it is not three numbers.
std::optional<glm::vec3> parse_point(std::string_view text);

} // namespace slf::cook
