// SPDX-License-Identifier: Apache-2.0
// CEOB reference decoder. based on: Miandji et al. 2013, Eq. 4: one element of H = mu + U S V^T
// is the cluster mean's (zero where the codec kept none, encoded_plane.h) plus a sum over the
// T_i non-zeros of S of U(xi1, r) * s * V(xi2, c).
#include <algorithm>
#include <cstddef>

#include "method_decoders.h"

namespace slf::detail {
namespace {

struct ExemplarView {
  const float* mean; // m1 x m2 row-major: the cluster's
  const float* u;    // m1 x m1 row-major
  const float* v;    // m2 x m2 row-major
};

ExemplarView exemplar(const EncodedPlane& p, std::size_t i) {
  const CeobLayout layout{p.m1, p.m2};
  const float* mean = p.cluster_dictionary(p.cluster_of[i]);
  const float* u = mean + layout.pair_offset(p.exemplar_of[i]);
  return {mean, u, u + layout.u_floats()};
}

} // namespace

float ceob_decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2) {
  const ExemplarView e = exemplar(p, i);
  const float* urow = e.u + static_cast<std::size_t>(xi1) * p.m1;
  const float* vrow = e.v + static_cast<std::size_t>(xi2) * p.m2;
  float sum = e.mean[static_cast<std::size_t>(xi1) * p.m2 + static_cast<std::size_t>(xi2)];
  for (std::uint64_t j = p.coefficient_offset[i]; j < p.coefficient_offset[i + 1]; ++j) {
    const Coefficient& c = p.coefficients[j];
    sum += urow[ceob_row(c.index)] * c.value * vrow[ceob_col(c.index)];
  }
  return sum;
}

void ceob_decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out) {
  const ExemplarView e = exemplar(p, i);
  std::copy_n(e.mean, p.hrdf_size(), out.begin());
  // Each non-zero s at (r, c) adds s * U(:, r) V(:, c)^T: a rank-one outer product.
  for (std::uint64_t j = p.coefficient_offset[i]; j < p.coefficient_offset[i + 1]; ++j) {
    const Coefficient& c = p.coefficients[j];
    const std::uint32_t r = ceob_row(c.index), col = ceob_col(c.index);
    for (int a = 0; a < p.m1; ++a) {
      const float us = e.u[static_cast<std::size_t>(a) * p.m1 + r] * c.value;
      float* row = out.data() + static_cast<std::size_t>(a) * p.m2;
      for (int b = 0; b < p.m2; ++b) row[b] += us * e.v[static_cast<std::size_t>(b) * p.m2 + col];
    }
  }
}

} // namespace slf::detail
