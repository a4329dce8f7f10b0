// SPDX-License-Identifier: Apache-2.0
// Image comparison: PSNR against hand-computed values, the box filter as the pixel integral of a
// supersampled image, side-by-side strips, and clear errors for mismatched sizes.
#include "slf/cook/render/image_compare.h"

#include <cmath>

#include <gtest/gtest.h>

namespace slf::cook {
namespace {

RgbImage filled(int w, int h, glm::vec3 v) {
  RgbImage i;
  i.width = w;
  i.height = h;
  i.pixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), v);
  return i;
}

TEST(ImageCompare, PsnrUsesTheReferencesBrightestChannelAsPeak) {
  RgbImage ref = filled(4, 2, glm::vec3(0.5f));
  ref.at(3, 1) = glm::vec3(0.0f, 2.0f, 0.0f); // the peak: 2
  RgbImage img = ref;
  EXPECT_TRUE(std::isinf(image_psnr(img, ref)));
  img.at(0, 0).x += 0.1f; // one channel of 24 off by 0.1: MSE = 0.01 / 24
  EXPECT_NEAR(image_psnr(img, ref), 10.0 * std::log10(4.0 / (0.01 / 24.0)), 1e-4);
  EXPECT_THROW(image_psnr(filled(2, 2, glm::vec3(1.0f)), ref), std::invalid_argument);
  EXPECT_THROW(image_psnr(ref, filled(4, 2, glm::vec3(0.0f))), std::invalid_argument);
}

TEST(ImageCompare, BoxFilterAveragesEachBlock) {
  RgbImage fine = filled(4, 4, glm::vec3(0.0f));
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) fine.at(x, y) = glm::vec3(static_cast<float>(x + 4 * y), 1.0f, 0.0f);
  const RgbImage coarse = box_filter(fine, 2);
  ASSERT_EQ(coarse.width, 2);
  ASSERT_EQ(coarse.height, 2);
  EXPECT_FLOAT_EQ(coarse.at(0, 0).x, (0 + 1 + 4 + 5) / 4.0f);
  EXPECT_FLOAT_EQ(coarse.at(1, 1).x, (10 + 11 + 14 + 15) / 4.0f);
  EXPECT_FLOAT_EQ(coarse.at(1, 0).y, 1.0f);
  EXPECT_EQ(box_filter(fine, 1).pixels, fine.pixels);
  EXPECT_THROW(box_filter(fine, 3), std::invalid_argument);
  EXPECT_THROW(box_filter(fine, 0), std::invalid_argument);
}

TEST(ImageCompare, SideBySidePlacesImagesLeftToRightWithGaps) {
  const RgbImage a = filled(3, 2, glm::vec3(1.0f)), b = filled(3, 2, glm::vec3(2.0f));
  const RgbImage images[] = {a, b};
  const RgbImage strip = side_by_side(images, 2);
  ASSERT_EQ(strip.width, 8);
  ASSERT_EQ(strip.height, 2);
  EXPECT_EQ(strip.at(2, 1), glm::vec3(1.0f));
  EXPECT_EQ(strip.at(3, 0), glm::vec3(0.0f)); // the gap
  EXPECT_EQ(strip.at(5, 1), glm::vec3(2.0f));
  const RgbImage mismatched[] = {a, filled(2, 2, glm::vec3(0.0f))};
  EXPECT_THROW(side_by_side(mismatched), std::invalid_argument);
}

} // namespace
} // namespace slf::cook
