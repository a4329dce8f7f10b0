// SPDX-License-Identifier: Apache-2.0
#include "slf/decode/decode.h"

#include <vector>


namespace slf {

float decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2) {
  // Subsampled planes: nearest encoded cell (each covers s x s full-resolution cells).
  xi1 /= p.subsample;
  xi2 /= p.subsample;
  return method_traits(p.method).decode_sample(p, i, xi1, xi2);
}

void decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out) {
  const auto decode_encoded = [&](std::span<float> dst) { method_traits(p.method).decode_hrdf(p, i, dst); };
  if (p.subsample == 1) {
    decode_encoded(out);
    return;
  }
  thread_local std::vector<float> coarse;
  coarse.resize(p.hrdf_size());
  decode_encoded(coarse);
  const int s = p.subsample, fm2 = p.full_m2();
  for (int r = 0; r < p.full_m1(); ++r)
    for (int c = 0; c < fm2; ++c)
      out[static_cast<std::size_t>(r * fm2 + c)] = coarse[static_cast<std::size_t>((r / s) * p.m2 + c / s)];
}

} // namespace slf
