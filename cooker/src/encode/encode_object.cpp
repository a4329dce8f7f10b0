// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/encode/encode_object.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/cluster/kmeans.h"

namespace slf::cook {
namespace {

using Clock = std::chrono::steady_clock;

// A plane as it is encoded: full resolution, or 2x downsampled (`storage` holds it then).
const HrdfPlane& source_plane(const HrdfPlane& full, const PlaneParams& pp, HrdfPlane& storage) {
  if (!pp.subsample_2x) return full;
  storage = downsample_2x(full);
  return storage;
}

// Runs `f`, prefixing the plane's name to what it throws.
template <class F>
auto for_plane(int p, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(kPlaneNames[p]) + " plane: " + e.what());
  } catch (const std::logic_error& e) { // a codec's bug (encode_plane's finiteness checks)
    throw std::logic_error(std::string(kPlaneNames[p]) + " plane: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(kPlaneNames[p]) + " plane: " + e.what());
  }
}

} // namespace

ObjectClusters cluster_object(const RawSlf& slf, const ObjectEncodeParams& params, const PlaneHook& before_plane) {
  ObjectClusters out;
  for (int p = 0; p < 3; ++p) {
    if (before_plane) before_plane(p);
    HrdfPlane storage;
    const HrdfPlane& source = source_plane(slf.planes[p], params.planes[p], storage);
    out[p] = for_plane(p, [&] {
      return kmeans_l1(HrdfSet{source.values, source.m1, source.m2},
                       {.clusters = params.clusters, .seed = params.options.seed, .threads = params.options.threads})
          .cluster_of;
    });
  }
  return out;
}

EncodedObject encode_object(const RawSlf& slf, const ObjectEncodeParams& params, const ObjectClusters& clusters,
                      const PlaneHook& before_plane) {
  const auto start = Clock::now();
  const Codec& codec = codec_for(params.method);
  EncodedObject out;
  for (int p = 0; p < 3; ++p) {
    if (before_plane) before_plane(p);
    const HrdfPlane& full = slf.planes[p];
    PlaneParams pp = params.planes[p];
    pp.codec.peak = slf.peak;
    HrdfPlane storage;
    const HrdfPlane& source = source_plane(full, pp, storage);
    out.planes[p] = for_plane(p, [&] {
      codec.check(pp.codec, source.m1, source.m2);
      if (!codec.uses_clusters()) return encode_plane(source, std::vector<std::uint32_t>(source.n, 0), codec, pp.codec, params.options);
      if (clusters[p].size() != source.n)
        throw std::invalid_argument("cluster ids do not match the plane (" + std::to_string(clusters[p].size()) + " for " +
                                    std::to_string(source.n) + " HRDFs)");
      return encode_plane(source, clusters[p], codec, pp.codec, params.options);
    });
    if (pp.subsample_2x) out.planes[p].subsample = 2;
    out.bytes[p] = codec.byte_cost(out.planes[p]);
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const ObjectMetrics quality = compare_encoded_object(slf, out.planes);
  out.metrics = quality.planes;
  out.rgb = quality.rgb;
  return out;
}

EncodedObject encode_object(const RawSlf& slf, const ObjectEncodeParams& params) {
  const auto start = Clock::now();
  ObjectClusters clusters;
  if (codec_for(params.method).uses_clusters()) clusters = cluster_object(slf, params);
  EncodedObject out = encode_object(slf, params, clusters);
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

std::size_t raw_bytes_fp16(const RawSlf& slf) {
  return slf.planes[0].values.size() * 3 * 2;
}

} // namespace slf::cook
