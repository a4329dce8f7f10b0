// SPDX-License-Identifier: Apache-2.0
// Encoding one plane: cluster ids in, EncodedPlane out, parallel over clusters with oneTBB.
#pragma once

#include <cstdint>
#include <span>

#include "slf/cook/encode/codec.h"
#include "slf/core/hrdf_plane.h"

namespace slf::cook {

struct EncodeOptions {
  std::uint64_t seed = 1;
  int threads = 0;           // 0: all cores. Output is identical for any value.
  bool round_to_fp16 = true; // store dictionaries and coefficients at the storage precision
};

// Trains one dictionary per cluster and encodes every HRDF of `plane`. `cluster_of` holds
// one id per HRDF (ignored, as one cluster, for codecs that do not cluster). Throws
// std::invalid_argument for bad parameters (Codec::check) or mismatched sizes, and
// std::runtime_error if a value does not fit fp16 when options.round_to_fp16 is set.
EncodedPlane encode_plane(const HrdfPlane& plane, std::span<const std::uint32_t> cluster_of, const Codec& codec,
                          const CodecParams& params, const EncodeOptions& options = {});

// Rounds every dictionary value and coefficient to an IEEE half (GLM's packHalf1x16; what the .slf
// asset stores), in place. Throws std::runtime_error, naming the value, if one is beyond
// the fp16 range. (encode_plane rounds each dictionary before encoding against it.)
void round_to_fp16(EncodedPlane& plane);

} // namespace slf::cook
