// SPDX-License-Identifier: Apache-2.0
#include "slf/core/method.h"

#include <array>
#include <string>

#include "../decode/method_decoders.h"
#include "slf/math/sh_basis.h"

namespace slf {
namespace {

std::size_t ceob_floats(int m1, int m2, std::uint32_t atoms) { return CeobLayout{m1, m2}.floats(atoms); }
std::size_t cpca_floats(int m1, int m2, std::uint32_t atoms) {
  const std::size_t m = static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2);
  return m + m * atoms; // the mean, then V
}
std::size_t ksvd_floats(int m1, int m2, std::uint32_t atoms) {
  return static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2) * atoms; // D
}
std::size_t no_floats(int, int, std::uint32_t) { return 0; } // SH: an analytic basis

constexpr std::uint32_t kUnbounded = 0xFFFFFFFFu;

// One row per method, in Method order (method_test.cpp checks both).
const std::array<MethodTraits, kMethodCount> kTable{{
    {Method::ceob, "ceob", "CEOB", true, true, IndexScheme::position, 65536, ceob_floats, detail::ceob_decode_sample,
     detail::ceob_decode_hrdf},
    {Method::cpca, "cpca", "CPCA", true, false, IndexScheme::atom, kUnbounded, cpca_floats, detail::cpca_decode_sample,
     detail::cpca_decode_hrdf},
    {Method::sh, "sh", "SH", false, false, IndexScheme::atom, (kShMaxBand + 1) * (kShMaxBand + 1), no_floats,
     detail::sh_decode_sample, detail::sh_decode_hrdf},
    {Method::ksvd, "ksvd", "K-SVD", true, false, IndexScheme::atom, kUnbounded, ksvd_floats, detail::ksvd_decode_sample,
     detail::ksvd_decode_hrdf},
}};

} // namespace

std::span<const MethodTraits> method_table() { return kTable; }

const MethodTraits& method_traits(Method m) { return kTable[static_cast<std::size_t>(m)]; }

const MethodTraits* find_method(std::string_view name) {
  for (const MethodTraits& t : kTable)
    if (t.name == name) return &t;
  return nullptr;
}

std::string_view method_names() {
  static const std::string names = [] {
    std::string out;
    for (const MethodTraits& t : kTable) out.append(out.empty() ? "" : ", ").append(t.name);
    return out;
  }();
  return names;
}

} // namespace slf
