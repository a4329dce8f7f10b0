#include "slf/decode/decode.h"

#include <vector>

#include "method_decoders.h"

namespace slf {

float decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2) {
  // Subsampled planes: nearest encoded cell (each covers s x s full-resolution cells).
  xi1 /= p.subsample;
  xi2 /= p.subsample;
  switch (p.method) {
  case Method::ceob: return detail::ceob_decode_sample(p, i, xi1, xi2);
  case Method::cpca: return detail::cpca_decode_sample(p, i, xi1, xi2);
  case Method::sh: return detail::sh_decode_sample(p, i, xi1, xi2);
  case Method::ksvd: return detail::ksvd_decode_sample(p, i, xi1, xi2);
  }
  return 0.0f;
}

void decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out) {
  const auto decode_encoded = [&](std::span<float> dst) {
    switch (p.method) {
    case Method::ceob: detail::ceob_decode_hrdf(p, i, dst); break;
    case Method::cpca: detail::cpca_decode_hrdf(p, i, dst); break;
    case Method::sh: detail::sh_decode_hrdf(p, i, dst); break;
    case Method::ksvd: detail::ksvd_decode_hrdf(p, i, dst); break;
    }
  };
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
