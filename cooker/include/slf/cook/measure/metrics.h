// SPDX-License-Identifier: Apache-2.0
// Quality metrics (docs/metrics.md):
//   psnr_eq5  the paper's Eq. 5: 20 log10(l / sqrt((1/n) sum_i ||H_i - H^_i||_F^2)), l the
//             peak (brightest light's emitted radiance). Note the Frobenius norm is not
//             divided by m1*m2: it is the paper's definition, kept as printed.
//   psnr      ordinary PSNR over the HRDF values: 20 log10(max |H| / RMSE), RMSE per value.
//   rmse      per value.
#pragma once

#include <array>
#include <cstddef>

#include "slf/core/encoded_plane.h"
#include "slf/core/hrdf_plane.h"
#include "slf/core/raw_slf.h"

namespace slf::cook {

struct PlaneMetrics {
  double psnr_eq5 = 0.0;
  double psnr = 0.0;
  double rmse = 0.0;
  double sum_squared_error = 0.0; // over all n * m1 * m2 values
  double max_value = 0.0;         // max |H| of the reference
  std::size_t values = 0;
};

// Metrics from accumulated sums; infinite PSNR for an exact reconstruction.
PlaneMetrics metrics_from_sums(double sum_squared_error, double max_value, std::size_t n, std::size_t hrdf_size,
                               double peak);
// Reference plane against a reconstruction of the same shape.
PlaneMetrics compare_planes(const HrdfPlane& reference, const HrdfPlane& reconstruction, double peak);
// Reference plane against the reference decoder's reconstruction of `encoded`.
PlaneMetrics compare_encoded(const HrdfPlane& reference, const EncodedPlane& encoded, double peak);
// Decodes a whole plane (full resolution).
HrdfPlane decode_plane(const EncodedPlane& encoded);

// An encoded object's quality: each of the three planes against its reference plane of `slf`,
// and the object as linear RGB (BT.709, ycbcr.h) against the reference's RGB, all three
// channels in one Eq. 5 sum. HRDFs are decoded one at a time, so measuring never holds a second
// full-size copy of the RawSlf (DESIGN: a 512x512-texel object at 32x16 directions is 1.6 GB
// at fp32); the sums run in the same order as compare_planes over decode_plane, so the values
// are bit-identical to it. Precondition: the planes decode to slf's shape (validate()d).
struct ObjectMetrics {
  std::array<PlaneMetrics, 3> planes;
  PlaneMetrics rgb;
};
ObjectMetrics compare_encoded_object(const RawSlf& slf, const std::array<EncodedPlane, 3>& planes);

} // namespace slf::cook
