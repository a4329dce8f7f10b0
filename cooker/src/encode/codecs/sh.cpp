// SPDX-License-Identifier: Apache-2.0
// The SH codec: a truncated-SVD least-squares fit of the first t real SH basis functions to
// each HRDF. based on: Sloan et al. 2003; why least squares and why the cutoff: codecs/sh.h.
#include "slf/cook/encode/codecs/sh.h"

#include <cstddef>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <Eigen/SVD>
#include <fmt/format.h>

#include "slf/math/concentric_map.h"
#include "slf/math/sh_basis.h"

namespace slf::cook {
namespace {

constexpr std::uint32_t kShMaxFunctions = (kShMaxBand + 1) * (kShMaxBand + 1);
constexpr std::size_t kFp16Bytes = 2;

struct ShFit {
  Eigen::MatrixXd pseudo_inverse; // t x m1*m2
  std::uint32_t rank = 0;
};

// B = U S V^T; the pseudo-inverse keeps the singular values above sh_rank_cutoff() * S(0,0):
// V S^+ U^T, the minimum-norm least-squares solution on the well-conditioned subspace.
ShFit compute_fit(int m1, int m2, std::uint32_t t) {
  const Eigen::MatrixXd B = sh_design_matrix(m1, m2, t);
  // Jacobi, not BDCSVD: Eigen 3.4.0's BDCSVD loses orthogonality of the singular vectors on
  // rank-deficient input (ceob.cpp, full_svd), and high SH bands on the hemisphere are nearly so.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double threshold = sh_rank_cutoff() * s(0);
  Eigen::Index rank = 0;
  while (rank < s.size() && s(rank) > threshold) ++rank;
  ShFit fit;
  fit.rank = static_cast<std::uint32_t>(rank);
  fit.pseudo_inverse = svd.matrixV().leftCols(rank) * s.head(rank).cwiseInverse().asDiagonal() *
                       svd.matrixU().leftCols(rank).transpose();
  return fit;
}

// One fit per (m1, m2, t) for the program's lifetime. std::map never moves its nodes, so
// references handed out stay valid while other threads insert. The SVD runs outside the lock
// (it is deterministic, so a rare duplicate computation gives the same matrix and is dropped).
const ShFit& cached_fit(int m1, int m2, std::uint32_t t) {
  using Key = std::tuple<int, int, std::uint32_t>;
  static std::mutex mutex;
  static std::map<Key, ShFit> cache;
  const Key key{m1, m2, t};
  {
    const std::lock_guard lock(mutex);
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
  }
  ShFit fit = compute_fit(m1, m2, t);
  const std::lock_guard lock(mutex);
  return cache.try_emplace(key, std::move(fit)).first->second;
}

void require_shape(int m1, int m2, std::uint32_t t) {
  if (m1 <= 0 || m2 <= 0)
    throw std::invalid_argument(
        fmt::format("sh: angular resolution m1 x m2 = {} x {} is invalid; m1 and m2 must be >= 1", m1, m2));
  if (t == 0 || t > kShMaxFunctions)
    throw std::invalid_argument(fmt::format(
        "sh: t = {} is out of range; t (SH basis functions per HRDF) must be in [1, {}] (bands 0..{})", t,
        kShMaxFunctions, kShMaxBand));
}

class ShCodec final : public Codec {
public:
  Method method() const override { return Method::sh; }

  void check(const CodecParams& params, int m1, int m2) const override {
    require_shape(m1, m2, params.t);
    const std::uint64_t directions = static_cast<std::uint64_t>(m1) * static_cast<std::uint64_t>(m2);
    if (params.t > directions)
      throw std::invalid_argument(fmt::format(
          "sh: t = {} exceeds the m1*m2 = {} directions of an HRDF ({} x {}); the least-squares fit "
          "needs t in [1, {}]",
          params.t, directions, m1, m2, directions));
  }

  // One global analytic basis: clustering would only repeat the same fit per cluster.
  bool uses_clusters() const override { return false; }

  // t basis functions (bands in order); k and epsilon do not apply.
  CodecParams resolve(const CodecRequest& r) const override { return {.t = r.t.value_or(r.default_t)}; }

  std::uint32_t atoms(const CodecParams& params) const override { return params.t; }

  // The basis is analytic: dictionary_size(Method::sh, ...) == 0.
  TrainedDictionary train(const HrdfSet&, const CodecParams& params, std::uint64_t) const override {
    return {{}, params.t};
  }
  std::vector<float> keep_atoms(std::span<const float>, const CodecParams&, int, int, std::uint32_t) const override {
    return {};
  }

  // All t coefficients in band order (index j ascending), so an LOD prefix is a band-limited
  // truncation (encoded_plane.h).
  HrdfCode encode(std::span<const float>, std::span<const float> hrdf, const CodecParams& params, int m1,
                  int m2) const override {
    check(params, m1, m2);
    const std::size_t m = static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2);
    if (hrdf.size() != m)
      throw std::invalid_argument(fmt::format("sh: HRDF holds {} values, expected m1*m2 = {}", hrdf.size(), m));
    const Eigen::MatrixXd& fit = cached_fit(m1, m2, params.t).pseudo_inverse;
    const Eigen::VectorXd h =
        Eigen::Map<const Eigen::VectorXf>(hrdf.data(), static_cast<Eigen::Index>(m)).cast<double>();
    const Eigen::VectorXd c = fit * h;
    HrdfCode code;
    code.coefficients.resize(params.t);
    for (std::uint32_t j = 0; j < params.t; ++j) code.coefficients[j] = {j, static_cast<float>(c(j))};
    return code;
  }

};

} // namespace

const Codec& sh_codec() {
  static const ShCodec codec;
  return codec;
}

Eigen::MatrixXd sh_design_matrix(int m1, int m2, std::uint32_t t) {
  require_shape(m1, m2, t);
  Eigen::MatrixXd B(static_cast<Eigen::Index>(m1) * m2, static_cast<Eigen::Index>(t));
  std::vector<double> basis(t);
  for (int r = 0; r < m1; ++r) {
    for (int c = 0; c < m2; ++c) {
      sh_eval(cell_direction(m1, m2, r, c), basis);
      const Eigen::Index alpha = static_cast<Eigen::Index>(r) * m2 + c;
      for (std::uint32_t j = 0; j < t; ++j) B(alpha, static_cast<Eigen::Index>(j)) = basis[j];
    }
  }
  return B;
}

const Eigen::MatrixXd& sh_fit_matrix(int m1, int m2, std::uint32_t t) {
  require_shape(m1, m2, t);
  return cached_fit(m1, m2, t).pseudo_inverse;
}

std::uint32_t sh_fit_rank(int m1, int m2, std::uint32_t t) {
  require_shape(m1, m2, t);
  return cached_fit(m1, m2, t).rank;
}

} // namespace slf::cook
