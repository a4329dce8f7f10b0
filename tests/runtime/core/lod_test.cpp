// SPDX-License-Identifier: Apache-2.0
#include "slf/core/lod.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "slf/decode/decode.h"

namespace slf {
namespace {

TEST(Lod, CoefficientBudgetHalvesPerLevelRoundingUp) {
  EXPECT_EQ(lod_coefficients(32, 0), 32u);
  EXPECT_EQ(lod_coefficients(32, 1), 16u);
  EXPECT_EQ(lod_coefficients(32, 5), 1u);
  EXPECT_EQ(lod_coefficients(32, 9), 1u);
  EXPECT_EQ(lod_coefficients(33, 1), 17u);
  EXPECT_EQ(lod_coefficients(5, 2), 2u);
  EXPECT_EQ(lod_coefficients(7, 40), 1u);
  EXPECT_EQ(lod_level_count(32), 6);
  EXPECT_EQ(lod_level_count(16), 5);
  EXPECT_EQ(lod_level_count(3), 3); // 3, 2, 1
  EXPECT_EQ(lod_level_count(1), 1);
  for (std::uint32_t t = 1; t < 100; ++t) {
    const int levels = lod_level_count(t);
    EXPECT_EQ(lod_coefficients(t, levels - 1), 1u) << t;
    if (levels > 1) {
      EXPECT_GT(lod_coefficients(t, levels - 2), 1u) << t;
    }
  }
}

// A K-SVD plane, 2x2 HRDFs, atoms e0..e2 (unit basis vectors), so a decoded HRDF shows which
// coefficients it kept.
EncodedPlane tiny_ksvd() {
  EncodedPlane p;
  p.method = Method::ksvd;
  p.m1 = 2;
  p.m2 = 2;
  p.atoms = 3;
  p.cluster_of = {0, 0, 0};
  for (int alpha = 0; alpha < 4; ++alpha)
    for (int atom = 0; atom < 3; ++atom) p.dictionary.push_back(alpha == atom ? 1.0f : 0.0f);
  p.dictionary_offset = {0, p.dictionary.size()};
  p.coefficients = {{2, 4.0f}, {0, -2.0f}, {1, 1.0f}, {1, 3.0f}, {0, 0.5f}};
  p.coefficient_offset = {0, 3, 3, 5}; // HRDF 1 has no coefficients
  return p;
}

TEST(Lod, LevelChoiceFollowsScreenSizeLikeAMip) {
  // One texel per pixel or more pixels: full detail; each halving of the pixels: one level.
  EXPECT_EQ(choose_lod_level(64, 64, 0.0, 5), 0);
  EXPECT_EQ(choose_lod_level(64, 640, 0.0, 5), 0);
  EXPECT_EQ(choose_lod_level(64, 33, 0.0, 5), 0);
  EXPECT_EQ(choose_lod_level(64, 32, 0.0, 5), 1);
  EXPECT_EQ(choose_lod_level(64, 16, 0.0, 5), 2);
  EXPECT_EQ(choose_lod_level(64, 1, 0.0, 5), 4);  // clamped to the coarsest of 5 levels
  EXPECT_EQ(choose_lod_level(64, 16, 1.0, 5), 3); // a bias shifts it
  EXPECT_EQ(choose_lod_level(64, 16, -1.5, 5), 0);
  EXPECT_EQ(choose_lod_level(64, 0, 0.0, 5), 4);  // off screen: the coarsest
  EXPECT_EQ(choose_lod_level(64, 16, 0.0, 1), 0); // a plane with one level
  EXPECT_EQ(choose_lod_level(64, 16, 0.0, 0), 0);
  EXPECT_EQ(choose_lod_level(std::nan(""), 16, 0.0, 5), 0);
  EXPECT_EQ(choose_lod_level(64, std::numeric_limits<double>::infinity(), 0.0, 5), 0);
  EXPECT_EQ(choose_lod_level(0, 16, 0.0, 5), 0);
}

TEST(Lod, TruncationKeepsTheLeadingCoefficientsOfEveryHrdf) {
  const EncodedPlane p = tiny_ksvd();
  ASSERT_EQ(validate(p), "");
  EXPECT_EQ(lod_budget(p), 3u);
  const EncodedPlane cut = truncate_to_lod(p, 1);
  ASSERT_EQ(validate(cut), "");
  ASSERT_EQ(cut.n(), 3u);
  EXPECT_EQ(cut.coefficient_count(0), 1u);
  EXPECT_EQ(cut.coefficient_count(1), 0u);
  EXPECT_EQ(cut.coefficient_count(2), 1u);
  EXPECT_FLOAT_EQ(decode_sample(cut, 0, 1, 0), 4.0f); // alpha 2 kept
  EXPECT_FLOAT_EQ(decode_sample(cut, 0, 0, 0), 0.0f); // alpha 0 dropped
  EXPECT_FLOAT_EQ(decode_sample(cut, 2, 0, 1), 3.0f);
  EXPECT_FLOAT_EQ(decode_sample(cut, 2, 0, 0), 0.0f);

  const EncodedPlane all = truncate_to_lod(p, 3);
  EXPECT_EQ(all.coefficients, p.coefficients);
  EXPECT_EQ(all.coefficient_offset, p.coefficient_offset);
  const EncodedPlane none = truncate_to_lod(p, 0);
  ASSERT_EQ(validate(none), "");
  EXPECT_TRUE(none.coefficients.empty());
}

} // namespace
} // namespace slf
