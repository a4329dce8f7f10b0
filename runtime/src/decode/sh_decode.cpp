// SPDX-License-Identifier: Apache-2.0
// SH reference decoder. based on: Sloan et al. 2003: the HRDF is a real SH series evaluated
// at the cell's centre direction (the direction the codec fitted it at).
#include <array>
#include <cstddef>

#include "method_decoders.h"
#include "slf/math/concentric_map.h"
#include "slf/math/sh_basis.h"

namespace slf::detail {

float sh_decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2) {
  std::array<double, (kShMaxBand + 1) * (kShMaxBand + 1)> basis;
  sh_eval(cell_direction(p.m1, p.m2, xi1, xi2), std::span(basis.data(), p.atoms));
  double sum = 0.0;
  for (std::uint64_t j = p.coefficient_offset[i]; j < p.coefficient_offset[i + 1]; ++j)
    sum += static_cast<double>(p.coefficients[j].value) * basis[p.coefficients[j].index];
  return static_cast<float>(sum);
}

void sh_decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out) {
  for (int r = 0; r < p.m1; ++r)
    for (int c = 0; c < p.m2; ++c) out[static_cast<std::size_t>(r * p.m2 + c)] = sh_decode_sample(p, i, r, c);
}

} // namespace slf::detail
