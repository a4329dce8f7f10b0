// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/measure/lod_metrics.h"

#include "slf/core/lod.h"

namespace slf::cook {

std::vector<LodLevelMetrics> measure_lod_levels(const RawSlf& slf, const std::array<EncodedPlane, 3>& planes,
                                                int levels) {
  std::vector<LodLevelMetrics> out;
  for (int level = 0; level < levels; ++level) {
    LodLevelMetrics m;
    m.level = level;
    std::array<EncodedPlane, 3> cut;
    for (int p = 0; p < 3; ++p) {
      m.coefficients[p] = lod_coefficients(lod_budget(planes[p]), level);
      cut[p] = truncate_to_lod(planes[p], m.coefficients[p]);
    }
    const ObjectMetrics quality = compare_encoded_object(slf, cut);
    m.planes = quality.planes;
    m.rgb = quality.rgb;
    out.push_back(m);
  }
  return out;
}

} // namespace slf::cook
