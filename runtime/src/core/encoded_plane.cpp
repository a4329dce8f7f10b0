// SPDX-License-Identifier: Apache-2.0
#include "slf/core/encoded_plane.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>


namespace slf {

std::string_view method_name(Method m) {
  return static_cast<int>(m) < kMethodCount ? method_traits(m).name : std::string_view("unknown");
}

std::size_t dictionary_size(Method method, int m1, int m2, std::uint32_t atoms) {
  return method_traits(method).dictionary_floats(m1, m2, atoms);
}

bool cluster_has_mean(const EncodedPlane& p, std::size_t c) {
  if (p.method != Method::ceob || c >= p.clusters()) return false;
  const std::size_t m = CeobLayout{p.m1, p.m2}.mean_floats();
  const std::uint64_t begin = p.dictionary_offset[c];
  if (begin > p.dictionary.size() || m > p.dictionary.size() - begin) return false; // not a valid plane: validate() says why
  const float* mean = p.dictionary.data() + begin;
  return std::any_of(mean, mean + m, [](float v) { return v != 0.0f; });
}

bool has_cluster_means(const EncodedPlane& p) {
  for (std::size_t c = 0; c < p.clusters(); ++c)
    if (cluster_has_mean(p, c)) return true;
  return false;
}

std::string validate(const EncodedPlane& p) {
  if (static_cast<int>(p.method) >= kMethodCount) return fmt::format("unknown method {}", static_cast<int>(p.method));
  if (p.m1 <= 0 || p.m2 <= 0 || p.m1 > 4096 || p.m2 > 4096)
    return fmt::format("angular resolution {}x{} out of range", p.m1, p.m2);
  if (p.subsample != 1 && p.subsample != 2) return fmt::format("subsample {} is not 1 or 2", p.subsample);
  const MethodTraits& traits = method_traits(p.method);
  if (p.atoms == 0) return "atom count is 0";
  if (p.atoms > traits.max_atoms)
    return fmt::format("{} atoms exceed the {} that {} allows", p.atoms, traits.max_atoms, traits.display_name);
  const std::size_t n = p.n();
  const std::size_t clusters = p.clusters();
  if (clusters == 0) return "no clusters";
  if (p.dictionary_offset.front() != 0 || p.dictionary_offset.back() != p.dictionary.size())
    return "dictionary offsets do not span the dictionary";
  const std::size_t dict = dictionary_size(p.method, p.m1, p.m2, p.atoms);
  for (std::size_t c = 0; c < clusters; ++c) {
    if (p.dictionary_offset[c + 1] < p.dictionary_offset[c] || p.dictionary_offset[c + 1] - p.dictionary_offset[c] != dict)
      return fmt::format("cluster {}: dictionary holds {} floats, expected {}", c,
                         p.dictionary_offset[c + 1] - p.dictionary_offset[c], dict);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (p.cluster_of[i] >= clusters) return fmt::format("HRDF {}: cluster {} >= {}", i, p.cluster_of[i], clusters);
  if (traits.has_exemplars) {
    if (p.exemplar_of.size() != n) return "exemplar ids: one per HRDF expected";
    for (std::size_t i = 0; i < n; ++i)
      if (p.exemplar_of[i] >= p.atoms) return fmt::format("HRDF {}: exemplar {} >= {}", i, p.exemplar_of[i], p.atoms);
  } else if (!p.exemplar_of.empty()) {
    return "exemplar ids present for a method without exemplars";
  }
  if (p.coefficient_offset.size() != n + 1 || p.coefficient_offset.front() != 0 ||
      p.coefficient_offset.back() != p.coefficients.size())
    return "coefficient offsets do not span the coefficients";
  // Every offset is checked before any coefficient is read: a later decreasing offset must
  // not let an earlier HRDF's range run past the array.
  for (std::size_t i = 0; i < n; ++i)
    if (p.coefficient_offset[i + 1] < p.coefficient_offset[i]) return fmt::format("HRDF {}: offsets decrease", i);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint64_t j = p.coefficient_offset[i]; j < p.coefficient_offset[i + 1]; ++j) {
      const Coefficient& c = p.coefficients[j];
      if (traits.index == IndexScheme::position) {
        if (ceob_row(c.index) >= static_cast<std::uint32_t>(p.m1) || ceob_col(c.index) >= static_cast<std::uint32_t>(p.m2))
          return fmt::format("HRDF {}: coefficient position ({}, {}) outside {}x{}", i, ceob_row(c.index),
                             ceob_col(c.index), p.m1, p.m2);
      } else if (c.index >= p.atoms) {
        return fmt::format("HRDF {}: coefficient index {} >= {}", i, c.index, p.atoms);
      }
      if (!std::isfinite(c.value)) return fmt::format("HRDF {}: coefficient {} is not finite", i, j);
    }
  }
  for (std::size_t j = 0; j < p.dictionary.size(); ++j)
    if (!std::isfinite(p.dictionary[j])) return fmt::format("dictionary value {} is not finite", j);
  return {};
}

} // namespace slf
