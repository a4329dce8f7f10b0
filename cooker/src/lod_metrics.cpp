#include "slf/cook/lod_metrics.h"

#include "slf/cook/encode_slf.h"
#include "slf/lod.h"

namespace slf::cook {

std::vector<LodLevelMetrics> measure_lod_levels(const RawSlf& slf, const std::array<EncodedPlane, 3>& planes,
                                                int levels) {
  std::vector<LodLevelMetrics> out;
  for (int level = 0; level < levels; ++level) {
    LodLevelMetrics m;
    m.level = level;
    std::array<HrdfPlane, 3> decoded;
    for (int p = 0; p < 3; ++p) {
      m.coefficients[p] = lod_coefficients(lod_budget(planes[p]), level);
      decoded[p] = decode_plane(truncate_to_lod(planes[p], m.coefficients[p]));
      m.planes[p] = compare_planes(slf.planes[p], decoded[p], slf.peak);
    }
    m.rgb = compare_rgb(slf, decoded);
    out.push_back(m);
  }
  return out;
}

} // namespace slf::cook
