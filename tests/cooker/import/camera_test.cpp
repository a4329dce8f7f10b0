// SPDX-License-Identifier: Apache-2.0
// The view policy every tool shares (import/camera.h): an explicit view, then the named glTF
// camera, then the first perspective camera, then a framing view; and --look-from/--look-at
// parsing.
#include "slf/cook/import/camera.h"

#include <cmath>

#include <gtest/gtest.h>

namespace slf::cook {
namespace {

Camera perspective_at(glm::vec3 position, float yfov) {
  Camera c;
  c.world_from_camera[3] = glm::vec4(position, 1.0f);
  c.yfov = yfov;
  return c;
}

TEST(Camera, ChooseCameraFollowsThePrecedenceEveryToolShares) {
  Scene scene;
  const glm::vec3 lo(-1.0f), hi(1.0f);
  // No camera: the framing view.
  const PinholeCamera framing = framing_camera(lo, hi);
  EXPECT_EQ(choose_camera(scene, std::nullopt, std::nullopt, lo, hi).position, framing.position);
  // An orthographic first camera is skipped (only perspective cameras render).
  Camera ortho;
  ortho.orthographic = true;
  scene.cameras.push_back(ortho);
  EXPECT_EQ(choose_camera(scene, std::nullopt, std::nullopt, lo, hi).position, framing.position);
  EXPECT_THROW(choose_camera(scene, std::nullopt, 0, lo, hi), std::invalid_argument);
  // A perspective first camera is the default; an index picks another; a view beats both.
  scene.cameras.insert(scene.cameras.begin(), perspective_at({0, 1, 3}, 0.5f));
  scene.cameras.push_back(perspective_at({5, 0, 0}, 0.7f));
  EXPECT_EQ(choose_camera(scene, std::nullopt, std::nullopt, lo, hi).position, glm::vec3(0, 1, 3));
  EXPECT_FLOAT_EQ(choose_camera(scene, std::nullopt, std::nullopt, lo, hi).vertical_fov, 0.5f);
  EXPECT_EQ(choose_camera(scene, std::nullopt, 2, lo, hi).position, glm::vec3(5, 0, 0));
  PinholeCamera view;
  view.position = {9, 9, 9};
  EXPECT_EQ(choose_camera(scene, view, 2, lo, hi).position, glm::vec3(9, 9, 9));
  EXPECT_THROW(choose_camera(scene, std::nullopt, 7, lo, hi), std::invalid_argument);
}

TEST(Camera, ParsePointTakesExactlyThreeFiniteNumbers) {
  EXPECT_EQ(parse_point("1,2.5,-3"), glm::vec3(1.0f, 2.5f, -3.0f));
  EXPECT_EQ(parse_point("0,0,1e2"), glm::vec3(0.0f, 0.0f, 100.0f));
  EXPECT_FALSE(parse_point("1,2"));
  EXPECT_FALSE(parse_point("1,2,3,4"));
  EXPECT_FALSE(parse_point("1,2,3x"));
  EXPECT_FALSE(parse_point("a,b,c"));
  EXPECT_FALSE(parse_point("nan,0,0"));
  EXPECT_FALSE(parse_point("inf,0,0"));
  EXPECT_FALSE(parse_point(""));
}

} // namespace
} // namespace slf::cook
