// SPDX-License-Identifier: Apache-2.0
// One plane of a compressed surface light field, as the runtime sees it: cluster ids (the
// paper's chi), per-cluster dictionaries, and per-HRDF sparse or dense coefficients. The
// cooker's codecs produce it, the .slf format stores it, and the CPU reference decoders
// (decode.h) and the GPU shaders reconstruct from it.
//
// Dictionary layout of one cluster, by method (k = `atoms`, m = m1*m2):
//   CEOB  the cluster's mean mu (m values, row-major (xi1, xi2); all zero where the codec
//         keeps none), then k exemplar pairs, each U (m1 x m1, row-major, U(xi1, r)) then V
//         (m2 x m2, row-major, V(xi2, c)); H = mu + U S V^T (Eq. 1, 4 on the HRDFs less mu;
//         the paper has no mean, docs/codecs.md "Cluster means").
//   CPCA  the mean mu (m values), then V (m x k, row-major, V(alpha, j)), orthogonal
//         columns (Eq. 3). Coefficients are projections onto V, so V is not scaled by the
//         singular values; the product is the same as the paper's.
//   K-SVD D (m x k, row-major, D(alpha, atom)).
// Storage scale: the cooker stores orthonormal factors scaled so that coefficients are in
// radiance units — CEOB sqrt(m1) U and sqrt(m2) V, CPCA sqrt(m) V, K-SVD atoms of norm
// sqrt(m) — so a coefficient fits fp16 wherever the radiance does (a constant HRDF of
// radiance L has the single coefficient L). The decoders do not depend on it: the product
// is the same; only Parseval carries a factor m (dropping a CEOB coefficient s costs m s^2).
//   SH    no dictionary: the real SH basis is analytic (sh_basis.h); one cluster, empty.
// Coefficient index, by method:
//   CEOB  (r << 16) | c, the position of the non-zero in S (Eq. 4's S(t,1), S(t,2)); packed
//         so that decoding needs a shift and a mask, not a division (m1, m2 <= 4096);
//   CPCA  component j; K-SVD atom id; SH basis function l(l+1)+m.
// Coefficients of an HRDF are stored in LOD order: descending magnitude (CEOB, K-SVD; with
// orthogonal exemplars a CEOB prefix is the best truncation), component order (CPCA, also
// the best truncation), band order (SH: a prefix is band-limited but, the hemisphere fit
// being least squares over a non-orthogonal basis, not the best fit; docs/codecs.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "slf/core/method.h"

namespace slf {

// CEOB coefficient positions (see above).
constexpr std::uint32_t ceob_index(std::uint32_t row, std::uint32_t col) { return (row << 16) | col; }
constexpr std::uint32_t ceob_row(std::uint32_t index) { return index >> 16; }
constexpr std::uint32_t ceob_col(std::uint32_t index) { return index & 0xFFFFu; }

// The method's name ("ceob", ...): method_traits(m).name.
std::string_view method_name(Method m);

struct Coefficient {
  std::uint32_t index = 0;
  float value = 0.0f;
  friend bool operator==(const Coefficient&, const Coefficient&) = default;
};

struct EncodedPlane {
  Method method = Method::ceob;
  int m1 = 0; // angular resolution of the encoded data
  int m2 = 0;
  int subsample = 1;       // 1, or 2 where the plane was encoded at half angular resolution
  std::uint32_t atoms = 0; // k: exemplar pairs, components, atoms or SH basis functions
  std::vector<std::uint32_t> cluster_of;        // n: chi_i
  std::vector<std::uint64_t> dictionary_offset; // clusters + 1
  std::vector<float> dictionary;
  std::vector<std::uint16_t> exemplar_of;        // CEOB: M_i as an index; empty otherwise
  std::vector<std::uint64_t> coefficient_offset; // n + 1
  std::vector<Coefficient> coefficients;

  std::size_t n() const { return cluster_of.size(); }
  std::size_t clusters() const { return dictionary_offset.empty() ? 0 : dictionary_offset.size() - 1; }
  std::size_t hrdf_size() const { return static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2); }
  // Angular resolution the decoders reconstruct (m * subsample).
  int full_m1() const { return m1 * subsample; }
  int full_m2() const { return m2 * subsample; }
  const float* cluster_dictionary(std::size_t c) const { return dictionary.data() + dictionary_offset[c]; }
  std::size_t coefficient_count(std::size_t i) const {
    return static_cast<std::size_t>(coefficient_offset[i + 1] - coefficient_offset[i]);
  }
};

// Where the parts of one CEOB cluster dictionary are (layout above), in floats from its start:
// the one place that arithmetic lives, for the codec, the decoders, the GPU layout and the tools.
struct CeobLayout {
  int m1 = 0, m2 = 0;
  std::size_t mean_floats() const { return static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2); }
  std::size_t u_floats() const { return static_cast<std::size_t>(m1) * static_cast<std::size_t>(m1); }
  std::size_t v_floats() const { return static_cast<std::size_t>(m2) * static_cast<std::size_t>(m2); }
  std::size_t pair_floats() const { return u_floats() + v_floats(); }
  std::size_t pair_offset(std::size_t a) const { return mean_floats() + a * pair_floats(); } // U of pair a; V follows
  std::size_t floats(std::size_t pairs) const { return pair_offset(pairs); }                 // the mean and `pairs` pairs
};

// Dictionary floats one cluster needs for `method` at this resolution and atom count.
std::size_t dictionary_size(Method method, int m1, int m2, std::uint32_t atoms);

// CEOB: whether cluster c's mean is non-zero (the codec kept one: docs/codecs.md, "Cluster
// means"); false for other methods and for a cluster whose dictionary is too short to hold one.
bool cluster_has_mean(const EncodedPlane& plane, std::size_t c);
// CEOB: whether any cluster's mean is non-zero (the .slf format stores the means only then).
bool has_cluster_means(const EncodedPlane& plane);

// Checks every count, offset and index so that the decoders can run without bounds checks.
// Returns an empty string when valid, else what is wrong and where. Safe on any input.
std::string validate(const EncodedPlane& plane);

} // namespace slf
