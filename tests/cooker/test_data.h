// SPDX-License-Identifier: Apache-2.0
// Small structured HRDF sets for the cooker's unit tests: each HRDF is a diffuse level plus
// one or two glossy lobes around directions drawn near one of a few "material" centres, so
// the data has clusters, angular structure and high-frequency content, like a baked SLF.
#pragma once

#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>

#include "slf/math/concentric_map.h"
#include "slf/cook/encode/codec.h"
#include "slf/cook/common/random.h"
#include "slf/core/hrdf_plane.h"

namespace slf::cook::testing {

inline HrdfPlane lobe_plane(std::size_t n, int m1, int m2, std::uint64_t seed, int groups = 3, double sharpness = 40.0) {
  HrdfPlane plane(n, m1, m2);
  Rng rng(seed);
  std::vector<glm::dvec3> centre(static_cast<std::size_t>(groups));
  for (auto& c : centre) c = glm::normalize(glm::dvec3(rng.normal(), rng.normal(), std::abs(rng.normal()) + 0.5));
  for (std::size_t i = 0; i < n; ++i) {
    const auto g = static_cast<std::size_t>(rng.below(static_cast<std::uint64_t>(groups)));
    const glm::dvec3 axis = glm::normalize(centre[g] + 0.25 * glm::dvec3(rng.normal(), rng.normal(), rng.normal()));
    const double diffuse = 0.2 + 0.3 * rng.uniform();
    const double gloss = 1.0 + 2.0 * rng.uniform();
    const double width = sharpness * (0.5 + rng.uniform()) * (1.0 + static_cast<double>(g));
    for (int a = 0; a < m1; ++a)
      for (int b = 0; b < m2; ++b) {
        const glm::dvec3 w = glm::dvec3(cell_direction(m1, m2, a, b));
        const double lobe = std::exp(width * (glm::dot(w, axis) - 1.0));
        plane.at(i, a, b) = static_cast<float>(diffuse * w.z + gloss * lobe);
      }
  }
  return plane;
}

inline HrdfSet as_set(const HrdfPlane& p) { return HrdfSet{p.values, p.m1, p.m2}; }

} // namespace slf::cook::testing
