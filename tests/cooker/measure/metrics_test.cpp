// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/measure/metrics.h"

#include "slf/cook/encode/encode_object.h"
#include "slf/cook/common/random.h"
#include "slf/math/ycbcr.h"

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

namespace slf::cook {
namespace {

// The streaming object measurement equals the whole-plane one bit for bit (same sums, same
// order), for a subsampled chroma plane too.
TEST(Metrics, ObjectMeasurementStreamsToTheSameValuesAsWholePlanes) {
  RawSlf slf = make_raw_slf(40, 8, 4);
  Rng rng(3);
  for (auto& plane : slf.planes)
    for (float& v : plane.values) v = static_cast<float>(rng.uniform());
  slf.peak = 2.0f;
  ObjectEncodeParams params;
  params.method = Method::cpca;
  params.clusters = 2;
  for (auto& p : params.planes) p.codec = {.k = 3, .t = 3};
  params.planes[1].subsample_2x = true;
  const EncodedObject encoded = encode_object(slf, params);
  const ObjectMetrics streamed = compare_encoded_object(slf, encoded.planes);
  std::array<HrdfPlane, 3> decoded;
  for (int p = 0; p < 3; ++p) {
    decoded[p] = decode_plane(encoded.planes[p]);
    const PlaneMetrics whole = compare_planes(slf.planes[p], decoded[p], slf.peak);
    EXPECT_EQ(streamed.planes[p].sum_squared_error, whole.sum_squared_error) << p;
    EXPECT_EQ(streamed.planes[p].psnr_eq5, whole.psnr_eq5) << p;
    EXPECT_EQ(streamed.planes[p].max_value, whole.max_value) << p;
  }
  double sse = 0.0;
  for (std::size_t j = 0; j < slf.planes[0].values.size(); ++j) {
    const glm::vec3 ref = ycbcr_to_rgb({slf.planes[0].values[j], slf.planes[1].values[j], slf.planes[2].values[j]});
    const glm::vec3 rec = ycbcr_to_rgb({decoded[0].values[j], decoded[1].values[j], decoded[2].values[j]});
    for (int c = 0; c < 3; ++c) sse += (double(ref[c]) - rec[c]) * (double(ref[c]) - rec[c]);
  }
  EXPECT_EQ(streamed.rgb.sum_squared_error, sse);
  EXPECT_GT(sse, 0.0);
}

} // namespace
} // namespace slf::cook
