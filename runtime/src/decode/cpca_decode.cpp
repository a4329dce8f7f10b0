// SPDX-License-Identifier: Apache-2.0
// CPCA reference decoder. based on: Miandji et al. 2013, Eq. 3: H_i(alpha) = mu(alpha) +
// sum_j U(i, j) V(alpha, j), alpha = xi2 + xi1 * m2.
#include <cstddef>

#include "method_decoders.h"

namespace slf::detail {

float cpca_decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2) {
  const std::size_t m = p.hrdf_size();
  const std::size_t alpha = static_cast<std::size_t>(xi2 + xi1 * p.m2);
  const float* dict = p.cluster_dictionary(p.cluster_of[i]);
  const float* vrow = dict + m + alpha * p.atoms;
  float sum = dict[alpha];
  for (std::uint64_t j = p.coefficient_offset[i]; j < p.coefficient_offset[i + 1]; ++j)
    sum += p.coefficients[j].value * vrow[p.coefficients[j].index];
  return sum;
}

void cpca_decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out) {
  for (int r = 0; r < p.m1; ++r)
    for (int c = 0; c < p.m2; ++c) out[static_cast<std::size_t>(r * p.m2 + c)] = cpca_decode_sample(p, i, r, c);
}

} // namespace slf::detail
