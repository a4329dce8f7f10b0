// SPDX-License-Identifier: Apache-2.0
#include "slf/math/tangent_frame.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace slf {
namespace {

void expect_orthonormal_right_handed(const TangentFrame& f, float handedness = 1.0f) {
  EXPECT_NEAR(glm::length(f.t), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::length(f.b), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::length(f.n), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(f.t, f.b), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(f.t, f.n), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(f.b, f.n), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(glm::cross(f.t, f.b), f.n), handedness, 1e-5f);
}

TEST(TangentFrame, FromNormalIsOrthonormalEverywhere) {
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const float z = -1.0f + 2.0f * (i + 0.5f) / 40.0f;
      const float phi = 6.2831853f * j / 40.0f;
      const float r = std::sqrt(1 - z * z);
      const glm::vec3 n{r * std::cos(phi), r * std::sin(phi), z};
      const TangentFrame f = frame_from_normal(n * 3.0f);
      expect_orthonormal_right_handed(f);
      EXPECT_NEAR(glm::dot(f.n, n), 1.0f, 1e-5f);
    }
  expect_orthonormal_right_handed(frame_from_normal({0, 0, -1}));
  expect_orthonormal_right_handed(frame_from_normal({0, 0, 1}));
}

TEST(TangentFrame, FromNormalTangentFollowsTheTangentAndHandedness) {
  const glm::vec3 n = glm::normalize(glm::vec3(0.2f, 0.9f, 0.1f));
  const glm::vec4 t{1.0f, 0.3f, 0.0f, 1.0f};
  const TangentFrame f = frame_from_normal_tangent(n, t);
  expect_orthonormal_right_handed(f);
  // Gram-Schmidt: t is the tangent with its normal component removed.
  const glm::vec3 expected = glm::normalize(glm::vec3(t) - n * glm::dot(n, glm::vec3(t)));
  EXPECT_NEAR(glm::dot(f.t, expected), 1.0f, 1e-5f);
  const TangentFrame g = frame_from_normal_tangent(n, {t.x, t.y, t.z, -1.0f});
  EXPECT_NEAR(glm::dot(g.b, f.b), -1.0f, 1e-5f);
  expect_orthonormal_right_handed(g, -1.0f);
}

TEST(TangentFrame, DegenerateTangentFallsBackToNormal) {
  const glm::vec3 n{0, 1, 0};
  const TangentFrame f = frame_from_normal_tangent(n, {0, 2, 0, 1});
  expect_orthonormal_right_handed(f);
  const TangentFrame z = frame_from_normal_tangent(n, {0, 0, 0, 1});
  expect_orthonormal_right_handed(z);
}

TEST(TangentFrame, LocalWorldRoundTrip) {
  const TangentFrame f = frame_from_normal_tangent({0.3f, -0.2f, 0.9f}, {0.0f, 1.0f, 0.2f, 1.0f});
  const glm::vec3 w = glm::normalize(glm::vec3(0.4f, 0.5f, 0.6f));
  const glm::vec3 back = f.to_world(f.to_local(w));
  EXPECT_NEAR(glm::length(back - w), 0.0f, 1e-6f);
  EXPECT_NEAR(f.to_local(f.n).z, 1.0f, 1e-6f);
}

} // namespace
} // namespace slf
