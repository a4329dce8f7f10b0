// SPDX-License-Identifier: Apache-2.0
// The editor's image comparisons: the difference view is |a - b| times the gain, the heat map
// puts zero error at the bottom of its scale and the scale's error (the 99th percentile unless
// given) at the top, the wipe splits where asked, and frame-time percentiles are nearest-rank.
#include "slf/editor/compare_image.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace slf::editor {
namespace {

cook::RgbImage constant(int w, int h, glm::vec3 c) { return {w, h, std::vector<glm::vec3>(static_cast<std::size_t>(w * h), c)}; }

TEST(CompareImage, DifferenceIsTheAbsoluteErrorTimesTheGain) {
  cook::RgbImage a = constant(3, 2, glm::vec3(0.5f, 0.2f, 0.0f));
  const cook::RgbImage b = constant(3, 2, glm::vec3(0.25f, 0.3f, 0.0f));
  const cook::RgbImage d = abs_difference(a, b, 4.0f);
  for (const glm::vec3& p : d.pixels) {
    EXPECT_FLOAT_EQ(p.r, 1.0f);
    EXPECT_FLOAT_EQ(p.g, 0.4f);
    EXPECT_FLOAT_EQ(p.b, 0.0f);
  }
  EXPECT_THROW(abs_difference(a, constant(2, 3, glm::vec3(0.0f)), 1.0f), std::invalid_argument);
}

TEST(CompareImage, HeatMapSpansZeroToItsScale) {
  const cook::RgbImage ref = constant(100, 1, glm::vec3(0.0f));
  cook::RgbImage img = ref;
  for (int x = 0; x < 100; ++x) img.at(x, 0) = glm::vec3(static_cast<float>(x) / 99.0f); // luminance error = value
  const HeatMap given = heat_map(img, ref, 1.0f);
  EXPECT_EQ(given.scale, 1.0f);
  EXPECT_FLOAT_EQ(given.max_error, 1.0f);
  const glm::vec3 bottom = heat_colour(0.0f), top = heat_colour(1.0f);
  EXPECT_EQ(given.image.at(0, 0), bottom);
  EXPECT_EQ(given.image.at(99, 0), top);
  EXPECT_GT(top.r, 0.5f);   // red at the top
  EXPECT_GT(bottom.b, bottom.r); // blue at the bottom
  EXPECT_EQ(heat_colour(7.0f), top); // clamped
  EXPECT_EQ(heat_colour(-1.0f), bottom);
  // The colours of the scale differ along it (it is a scale, not a step).
  EXPECT_NE(heat_colour(0.25f), heat_colour(0.5f));
  EXPECT_NE(heat_colour(0.5f), heat_colour(0.75f));
}

TEST(CompareImage, HeatMapAutomaticScaleIgnoresTheTopPercent) {
  const cook::RgbImage ref = constant(1000, 1, glm::vec3(0.0f));
  cook::RgbImage img = constant(1000, 1, glm::vec3(0.1f));
  for (int x = 0; x < 5; ++x) img.at(x, 0) = glm::vec3(50.0f); // a light's silhouette
  const HeatMap h = heat_map(img, ref);
  EXPECT_NEAR(h.scale, 0.1f, 1e-6f);
  EXPECT_EQ(automatic_heat_scale(img, ref), h.scale);
  EXPECT_NEAR(h.max_error, 50.0f, 1e-4f);
  EXPECT_EQ(h.image.at(500, 0), heat_colour(1.0f)); // the common error is the top, not dark blue
  // All equal: the scale is that error; none: the scale is 0 and every pixel the bottom colour.
  EXPECT_EQ(heat_map(ref, ref).image.at(3, 0), heat_colour(0.0f));
}

TEST(CompareImage, WipeSplitsWhereAsked) {
  const cook::RgbImage l = constant(10, 2, glm::vec3(1.0f, 0.0f, 0.0f)), r = constant(10, 2, glm::vec3(0.0f, 0.0f, 1.0f));
  const cook::RgbImage w = wipe(l, r, 0.3f);
  EXPECT_EQ(w.at(2, 1), l.at(2, 1));
  EXPECT_EQ(w.at(3, 1), glm::vec3(1.0f)); // the line
  EXPECT_EQ(w.at(4, 0), r.at(4, 0));
  EXPECT_EQ(wipe(l, r, 0.0f).at(0, 0), r.at(0, 0));
  EXPECT_EQ(wipe(l, r, 1.0f).at(9, 0), l.at(9, 0));
  EXPECT_THROW(wipe(l, r, 1.5f), std::invalid_argument);
}

TEST(CompareImage, PercentilesAreNearestRank) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  const Percentiles p = percentiles(v);
  EXPECT_EQ(p.count, 100u);
  EXPECT_EQ(p.p50, 50.0);
  EXPECT_EQ(p.p95, 95.0);
  EXPECT_EQ(p.p99, 99.0);
  EXPECT_EQ(p.max, 100.0);
  EXPECT_EQ(percentiles({}).count, 0u);
  const std::vector<double> one{7.0};
  EXPECT_EQ(percentiles(one).p50, 7.0);
}

} // namespace
} // namespace slf::editor
