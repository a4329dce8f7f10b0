// SPDX-License-Identifier: Apache-2.0
// The tangent frame in which HRDF directions are expressed. The cooker (when it bakes) and
// the material shaders (when they decode) must build the same frame from the same vertex
// data; shaders/ mirrors this file and tests compare the two.
//
// Frame: n = normalize(normal); t = normalize(tangent - n * dot(n, tangent)) (Gram-Schmidt);
// b = cross(n, t) * sign, with sign the glTF tangent's w (handedness). Where no tangent is
// given, or it is parallel to n, the frame comes from the normal alone (Duff et al. 2017,
// "Building an Orthonormal Basis, Revisited"). That frame is continuous within each of the
// half-spaces n.z >= 0 and n.z < 0 but turns by 180 degrees across n.z = 0, so HRDFs of
// neighbouring points on either side of that seam are stored in rotated frames: meshes should
// carry tangents (from the file or generated from UVs) wherever HRDFs are interpolated.
#pragma once

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace slf {

struct TangentFrame {
  glm::vec3 t{1, 0, 0};
  glm::vec3 b{0, 1, 0};
  glm::vec3 n{0, 0, 1};

  glm::vec3 to_local(glm::vec3 w) const;
  glm::vec3 to_world(glm::vec3 w) const;
};

// Frame from a normal alone. `normal` need not be unit length but must be non-zero.
TangentFrame frame_from_normal(glm::vec3 normal);
// Frame from a normal and a glTF tangent (xyz direction, w = handedness +-1).
TangentFrame frame_from_normal_tangent(glm::vec3 normal, glm::vec4 tangent);

} // namespace slf
