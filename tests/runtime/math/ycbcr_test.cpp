// SPDX-License-Identifier: Apache-2.0
#include "slf/math/ycbcr.h"

#include <gtest/gtest.h>

namespace slf {
namespace {

TEST(YCbCr, RoundTrip) {
  for (float r : {0.0f, 0.1f, 1.0f, 37.5f})
    for (float g : {0.0f, 0.5f, 2.0f})
      for (float b : {0.0f, 0.25f, 100.0f}) {
        const glm::vec3 rgb{r, g, b};
        const glm::vec3 back = ycbcr_to_rgb(rgb_to_ycbcr(rgb));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], rgb[c], 1e-5f * (1.0f + rgb[c]));
      }
}

TEST(YCbCr, GreyHasNoChromaAndLumaIsItsValue) {
  const glm::vec3 ycc = rgb_to_ycbcr({3.0f, 3.0f, 3.0f});
  EXPECT_NEAR(ycc.x, 3.0f, 1e-6f);
  EXPECT_NEAR(ycc.y, 0.0f, 1e-6f);
  EXPECT_NEAR(ycc.z, 0.0f, 1e-6f);
}

TEST(YCbCr, PrimariesSpanTheChromaRange) {
  // BT.709: pure blue has Cb = 0.5, pure red Cr = 0.5 (per unit radiance).
  EXPECT_NEAR(rgb_to_ycbcr({0, 0, 1}).y, 0.5f, 1e-6f);
  EXPECT_NEAR(rgb_to_ycbcr({1, 0, 0}).z, 0.5f, 1e-6f);
  EXPECT_NEAR(rgb_to_ycbcr({0, 1, 0}).x, kLumaG, 1e-6f);
  static_assert(rgb_to_ycbcr({1, 1, 1}).x > 0.999f, "luma weights sum to 1");
}

} // namespace
} // namespace slf
