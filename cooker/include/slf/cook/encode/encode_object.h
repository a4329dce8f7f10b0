// SPDX-License-Identifier: Apache-2.0
// Encoding a whole object: the three YCbCr planes, each clustered and encoded with its own
// parameters (the paper's defaults: t = 32 for Y, 16 for Cb and Cr, k = 16), optionally at
// half angular resolution for the chroma planes (as video subsamples chroma, Section 1).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "slf/cook/encode/encode_plane.h"
#include "slf/cook/measure/metrics.h"
#include "slf/core/raw_slf.h"

namespace slf::cook {

struct PlaneParams {
  CodecParams codec;
  bool subsample_2x = false; // encode at (m1/2) x (m2/2); decoders upsample (nearest)
};

struct ObjectEncodeParams {
  Method method = Method::ceob;
  std::size_t clusters = 8; // tau, per plane
  std::array<PlaneParams, 3> planes{PlaneParams{CodecParams{.k = 16, .t = 32}},
                                    PlaneParams{CodecParams{.k = 16, .t = 16}},
                                    PlaneParams{CodecParams{.k = 16, .t = 16}}};
  EncodeOptions options;
};

struct EncodedObject {
  std::array<EncodedPlane, 3> planes;
  std::array<PlaneMetrics, 3> metrics; // each plane against its full-resolution reference
  std::array<std::size_t, 3> bytes{};  // Codec::byte_cost per plane
  PlaneMetrics rgb;                    // the object: linear RGB reconstruction vs reference
  double seconds = 0.0;                // clustering + training + encoding
  std::size_t total_bytes() const { return bytes[0] + bytes[1] + bytes[2]; }
};

// Cluster ids per plane (Y, Cb, Cr): K-Means++ under L1 of each plane as it is encoded (at
// half angular resolution where subsampled). They depend on params.clusters, the plane's
// subsampling and options.seed, not on the method, so a cook clusters an object once and
// encodes it with every method from the same ids.
using ObjectClusters = std::array<std::vector<std::uint32_t>, 3>;
// `before_plane`, when set, is called with 0, 1, 2 before each plane's work: a caller that
// wants to cancel throws from it (the cook's Ctrl-C), and nothing half-done escapes.
using PlaneHook = std::function<void(int plane)>;
ObjectClusters cluster_object(const RawSlf& slf, const ObjectEncodeParams& params, const PlaneHook& before_plane = {});

// Encodes every plane of `slf` from `clusters` (cluster_object's, for the same params; ignored by
// codecs that do not cluster); each plane's CodecParams::peak is set from slf.peak. Throws
// std::invalid_argument for bad parameters (naming the plane).
EncodedObject encode_object(const RawSlf& slf, const ObjectEncodeParams& params, const ObjectClusters& clusters,
                      const PlaneHook& before_plane = {});
// cluster_object, then encode_object (EncodedObject::seconds counts both).
EncodedObject encode_object(const RawSlf& slf, const ObjectEncodeParams& params);


// Uncompressed size of the planes at fp16, for compression ratios.
std::size_t raw_bytes_fp16(const RawSlf& slf);

} // namespace slf::cook
