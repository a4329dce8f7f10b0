// SPDX-License-Identifier: Apache-2.0
// K-SVD reference decoder. based on: Bryt & Elad 2008: H_i = D x_i with x_i sparse, so one
// element is sum_t D(alpha, atom_t) x_t.
#include <cstddef>

#include "method_decoders.h"

namespace slf::detail {

float ksvd_decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2) {
  const std::size_t alpha = static_cast<std::size_t>(xi2 + xi1 * p.m2);
  const float* drow = p.cluster_dictionary(p.cluster_of[i]) + alpha * p.atoms;
  float sum = 0.0f;
  for (std::uint64_t j = p.coefficient_offset[i]; j < p.coefficient_offset[i + 1]; ++j)
    sum += p.coefficients[j].value * drow[p.coefficients[j].index];
  return sum;
}

void ksvd_decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out) {
  for (int r = 0; r < p.m1; ++r)
    for (int c = 0; c < p.m2; ++c) out[static_cast<std::size_t>(r * p.m2 + c)] = ksvd_decode_sample(p, i, r, c);
}

} // namespace slf::detail
