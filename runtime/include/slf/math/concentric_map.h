// SPDX-License-Identifier: Apache-2.0
// Angular parameterization shared by the cooker, the runtime and the shaders.
//
// based on: Shirley & Chiu 1997, "A Low Distortion Map Between Disk and Square", and the
// equal-area lift of the unit disk to the hemisphere (z = 1 - r^2, xy scaled by sqrt(2 - r^2)).
// The composition maps equal areas of the unit square to equal solid angles, so each of the
// m1 x m2 HRDF cells covers exactly 2*pi / (m1*m2) steradians (the paper, Section 1).
//
// Conventions: directions are unit vectors in the sample point's tangent frame, z along the
// normal. Cell (xi1, xi2) covers u in [xi1/m1, (xi1+1)/m1), v in [xi2/m2, (xi2+1)/m2); the
// HRDF matrix is m1 rows by m2 columns and is stored row-major (alpha = xi2 + xi1*m2, Eq. 3).
//
// All functions are pure, thread-safe and safe on any finite input; inputs outside the
// documented domain are clamped to it (they arise only from float rounding).
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace slf {

// Unit square [0,1]^2 -> unit disk.
glm::vec2 square_to_disk(glm::vec2 u);
// Unit disk -> unit square; inverse of square_to_disk.
glm::vec2 disk_to_square(glm::vec2 d);

// Unit square -> upper hemisphere (z >= 0), equal-area.
glm::vec3 square_to_hemisphere(glm::vec2 u);
// Upper hemisphere -> unit square; inverse of square_to_hemisphere. Directions with z < 0
// are reflected to (x, y, |z|), so the result is always a valid square point.
glm::vec2 hemisphere_to_square(glm::vec3 w);

// Centre direction of cell (xi1, xi2) of an m1 x m2 grid. Requires 0 <= xi < m.
glm::vec3 cell_direction(int m1, int m2, int xi1, int xi2);
// Direction of a point (s1, s2) in [0,1)^2 inside cell (xi1, xi2), for stratified sampling.
glm::vec3 cell_direction(int m1, int m2, int xi1, int xi2, glm::vec2 s);
// The cell that contains direction w (z >= 0). Always returns a valid cell.
glm::ivec2 direction_to_cell(int m1, int m2, glm::vec3 w);

} // namespace slf
