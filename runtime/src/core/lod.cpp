// SPDX-License-Identifier: Apache-2.0
#include "slf/core/lod.h"

#include <algorithm>
#include <cmath>

namespace slf {

int choose_lod_level(double texels_across, double pixels_across, double bias, int levels) {
  const int coarsest = std::max(levels, 1) - 1;
  if (!std::isfinite(texels_across) || !std::isfinite(pixels_across) || !std::isfinite(bias) || !(texels_across > 0.0))
    return 0;
  if (!(pixels_across > 0.0)) return coarsest;
  const double level = std::floor(std::log2(texels_across / pixels_across) + bias);
  return static_cast<int>(std::clamp(level, 0.0, static_cast<double>(coarsest)));
}

std::uint32_t lod_budget(const EncodedPlane& plane) {
  std::size_t budget = 0;
  if (plane.coefficient_offset.size() != plane.n() + 1) return 0;
  for (std::size_t i = 0; i < plane.n(); ++i) budget = std::max(budget, plane.coefficient_count(i));
  return static_cast<std::uint32_t>(budget);
}

EncodedPlane truncate_to_lod(const EncodedPlane& plane, std::size_t max_coefficients) {
  EncodedPlane out;
  out.method = plane.method;
  out.m1 = plane.m1;
  out.m2 = plane.m2;
  out.subsample = plane.subsample;
  out.atoms = plane.atoms;
  out.cluster_of = plane.cluster_of;
  out.dictionary_offset = plane.dictionary_offset;
  out.dictionary = plane.dictionary;
  out.exemplar_of = plane.exemplar_of;
  const std::size_t n = plane.n();
  out.coefficient_offset.assign(n + 1, 0);
  if (plane.coefficient_offset.size() != n + 1) return out; // not a valid plane: nothing to cut
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t keep = std::min(plane.coefficient_count(i), max_coefficients);
    const auto first = plane.coefficients.begin() + static_cast<std::ptrdiff_t>(plane.coefficient_offset[i]);
    out.coefficients.insert(out.coefficients.end(), first, first + static_cast<std::ptrdiff_t>(keep));
    out.coefficient_offset[i + 1] = out.coefficients.size();
  }
  return out;
}

} // namespace slf
