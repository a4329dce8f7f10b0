#include "slf/cook/metrics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace slf::cook {
namespace {

TEST(Metrics, Eq5AndPlainPsnrOnKnownError) {
  HrdfPlane ref(2, 2, 2), rec(2, 2, 2);
  for (std::size_t i = 0; i < 2; ++i)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        ref.at(i, a, b) = 4.0f;
        rec.at(i, a, b) = 4.0f;
      }
  rec.at(0, 0, 0) = 5.0f; // one error of 1 in 8 values
  rec.at(1, 1, 1) = 2.0f; // one error of 2
  const PlaneMetrics m = compare_planes(ref, rec, 10.0);
  EXPECT_DOUBLE_EQ(m.sum_squared_error, 5.0);
  EXPECT_NEAR(m.rmse, std::sqrt(5.0 / 8.0), 1e-12);
  // Eq. 5: sqrt of (1/n) sum of squared Frobenius errors, n = 2 HRDFs.
  EXPECT_NEAR(m.psnr_eq5, 20.0 * std::log10(10.0 / std::sqrt(5.0 / 2.0)), 1e-9);
  EXPECT_NEAR(m.psnr, 20.0 * std::log10(4.0 / std::sqrt(5.0 / 8.0)), 1e-9);
}

TEST(Metrics, ExactReconstructionIsInfinitePsnr) {
  HrdfPlane ref(1, 2, 2);
  ref.values = {1, 2, 3, 4};
  const PlaneMetrics m = compare_planes(ref, ref, 1.0);
  EXPECT_EQ(m.psnr_eq5, std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.rmse, 0.0);
}

TEST(Metrics, ShapeMismatchIsAnError) {
  EXPECT_THROW(compare_planes(HrdfPlane(1, 2, 2), HrdfPlane(2, 2, 2), 1.0), std::invalid_argument);
}

} // namespace
} // namespace slf::cook
