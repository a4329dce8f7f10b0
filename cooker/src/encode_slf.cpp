#include "slf/cook/encode_slf.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "slf/cook/codec_registry.h"
#include "slf/cook/kmeans.h"
#include "slf/ycbcr.h"

namespace slf::cook {

EncodedSlf encode_slf(const RawSlf& slf, const SlfEncodeParams& params) {
  const auto start = std::chrono::steady_clock::now();
  const Codec& codec = codec_for(params.method);
  EncodedSlf out;
  std::array<HrdfPlane, 3> decoded;
  for (int p = 0; p < 3; ++p) {
    const HrdfPlane& full = slf.planes[p];
    PlaneParams pp = params.planes[p];
    pp.codec.peak = slf.peak;
    const HrdfPlane coarse = pp.subsample_2x ? downsample_2x(full) : HrdfPlane{};
    const HrdfPlane& source = pp.subsample_2x ? coarse : full;
    try {
      codec.check(pp.codec, source.m1, source.m2);
      std::vector<std::uint32_t> ids(source.n, 0);
      if (codec.uses_clusters()) {
        ids = kmeans_l1(HrdfSet{source.values, source.m1, source.m2},
                        {.clusters = params.clusters, .seed = params.options.seed, .threads = params.options.threads})
                  .cluster_of;
      }
      out.planes[p] = encode_plane(source, ids, codec, pp.codec, params.options);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(kPlaneNames[p]) + " plane: " + e.what());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string(kPlaneNames[p]) + " plane: " + e.what());
    }
    if (pp.subsample_2x) out.planes[p].subsample = 2;
    out.bytes[p] = codec.byte_cost(out.planes[p]);
    decoded[p] = decode_plane(out.planes[p]);
    out.metrics[p] = compare_planes(full, decoded[p], slf.peak);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  double sse = 0.0, max_value = 0.0;
  for (std::size_t j = 0; j < slf.planes[0].values.size(); ++j) {
    const glm::vec3 ref = ycbcr_to_rgb({slf.planes[0].values[j], slf.planes[1].values[j], slf.planes[2].values[j]});
    const glm::vec3 rec = ycbcr_to_rgb({decoded[0].values[j], decoded[1].values[j], decoded[2].values[j]});
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(ref[c]) - rec[c];
      sse += d * d;
      max_value = std::max(max_value, std::abs(static_cast<double>(ref[c])));
    }
  }
  out.rgb = metrics_from_sums(sse, max_value, slf.n, slf.planes[0].hrdf_size() * 3, slf.peak);
  return out;
}

std::size_t raw_bytes_fp16(const RawSlf& slf) {
  return slf.planes[0].values.size() * 3 * 2;
}

} // namespace slf::cook
