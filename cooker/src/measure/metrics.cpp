// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/measure/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "slf/decode/decode.h"
#include "slf/math/ycbcr.h"

namespace slf::cook {
namespace {

double psnr(double peak, double error) {
  if (error <= 0.0) return std::numeric_limits<double>::infinity();
  return 20.0 * std::log10(peak / error);
}

} // namespace

PlaneMetrics metrics_from_sums(double sum_squared_error, double max_value, std::size_t n, std::size_t hrdf_size,
                               double peak) {
  PlaneMetrics r;
  r.sum_squared_error = sum_squared_error;
  r.max_value = max_value;
  r.values = n * hrdf_size;
  if (n == 0 || hrdf_size == 0) return r;
  r.rmse = std::sqrt(sum_squared_error / static_cast<double>(r.values));
  // Eq. 5: the root of the mean over HRDFs of the squared Frobenius error.
  r.psnr_eq5 = psnr(peak, std::sqrt(sum_squared_error / static_cast<double>(n)));
  r.psnr = psnr(max_value, r.rmse);
  return r;
}

PlaneMetrics compare_planes(const HrdfPlane& reference, const HrdfPlane& reconstruction, double peak) {
  if (reference.n != reconstruction.n || reference.m1 != reconstruction.m1 || reference.m2 != reconstruction.m2)
    throw std::invalid_argument(fmt::format("metrics: shapes differ ({} x {}x{} vs {} x {}x{})", reference.n,
                                            reference.m1, reference.m2, reconstruction.n, reconstruction.m1,
                                            reconstruction.m2));
  double sse = 0.0, max_value = 0.0;
  for (std::size_t j = 0; j < reference.values.size(); ++j) {
    const double d = static_cast<double>(reference.values[j]) - reconstruction.values[j];
    sse += d * d;
    max_value = std::max(max_value, std::abs(static_cast<double>(reference.values[j])));
  }
  return metrics_from_sums(sse, max_value, reference.n, reference.hrdf_size(), peak);
}

HrdfPlane decode_plane(const EncodedPlane& encoded) {
  HrdfPlane out(encoded.n(), encoded.full_m1(), encoded.full_m2());
  for (std::size_t i = 0; i < out.n; ++i) decode_hrdf(encoded, i, out.hrdf(i));
  return out;
}

PlaneMetrics compare_encoded(const HrdfPlane& reference, const EncodedPlane& encoded, double peak) {
  return compare_planes(reference, decode_plane(encoded), peak);
}

ObjectMetrics compare_encoded_object(const RawSlf& slf, const std::array<EncodedPlane, 3>& planes) {
  for (int p = 0; p < 3; ++p)
    if (planes[p].n() != slf.n || planes[p].full_m1() != slf.m1 || planes[p].full_m2() != slf.m2)
      throw std::invalid_argument(fmt::format("metrics: {} plane decodes to {} x {}x{}, the reference is {} x {}x{}",
                                              kPlaneNames[p], planes[p].n(), planes[p].full_m1(), planes[p].full_m2(),
                                              slf.n, slf.m1, slf.m2));
  const std::size_t m = static_cast<std::size_t>(slf.m1) * static_cast<std::size_t>(slf.m2);
  std::array<std::vector<float>, 3> decoded;
  for (auto& d : decoded) d.resize(m);
  std::array<double, 3> sse{}, max_value{};
  double rgb_sse = 0.0, rgb_max = 0.0;
  for (std::size_t i = 0; i < slf.n; ++i) {
    for (int p = 0; p < 3; ++p) {
      decode_hrdf(planes[p], i, decoded[p]);
      const float* ref = slf.planes[p].values.data() + i * m;
      for (std::size_t a = 0; a < m; ++a) {
        const double d = static_cast<double>(ref[a]) - decoded[p][a];
        sse[p] += d * d;
        max_value[p] = std::max(max_value[p], std::abs(static_cast<double>(ref[a])));
      }
    }
    for (std::size_t a = 0; a < m; ++a) {
      const std::size_t j = i * m + a;
      const glm::vec3 ref = ycbcr_to_rgb({slf.planes[0].values[j], slf.planes[1].values[j], slf.planes[2].values[j]});
      const glm::vec3 rec = ycbcr_to_rgb({decoded[0][a], decoded[1][a], decoded[2][a]});
      for (int c = 0; c < 3; ++c) {
        const double d = static_cast<double>(ref[c]) - rec[c];
        rgb_sse += d * d;
        rgb_max = std::max(rgb_max, std::abs(static_cast<double>(ref[c])));
      }
    }
  }
  ObjectMetrics out;
  for (int p = 0; p < 3; ++p) out.planes[p] = metrics_from_sums(sse[p], max_value[p], slf.n, m, slf.peak);
  out.rgb = metrics_from_sums(rgb_sse, rgb_max, slf.n, m * 3, slf.peak);
  return out;
}

} // namespace slf::cook
