// SPDX-License-Identifier: Apache-2.0
// CPCA codec. based on: Miandji et al. 2013, Section 3 and Eq. 3; the eigenvectors of the Gram
// matrix of the smaller side for nc < m1*m2 (Miandji et al. 2011).
#include "slf/cook/encode/codecs/cpca.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "slf/cook/common/random.h"

namespace slf::cook {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

void orthogonalize(Vector& v, const Matrix& basis, Eigen::Index count) {
  // Twice is enough (Kahan/Parlett): keeps the found vectors orthogonal to machine precision.
  for (int pass = 0; pass < 2; ++pass)
    for (Eigen::Index j = 0; j < count; ++j) v -= basis.col(j).dot(v) * basis.col(j);
}

Vector random_vector(Eigen::Index size, Rng& rng) {
  Vector v(size);
  for (Eigen::Index i = 0; i < size; ++i) v[i] = rng.normal();
  return v;
}

class CpcaCodec final : public Codec {
public:
  Method method() const override { return Method::cpca; }

  void check(const CodecParams& p, int m1, int m2) const override {
    if (m1 <= 0 || m2 <= 0) throw std::invalid_argument(fmt::format("CPCA: angular resolution {}x{} is empty", m1, m2));
    const auto m = static_cast<std::uint32_t>(m1 * m2);
    if (p.k == 0 || p.k > m)
      throw std::invalid_argument(fmt::format("CPCA: k = {} components is out of range [1, {}] (m1*m2)", p.k, m));
  }

  // k = t components, each HRDF storing all k (a request's k does not apply: t is the count).
  CodecParams resolve(const CodecRequest& r) const override {
    const std::uint32_t t = r.t.value_or(r.default_t);
    return {.k = t, .t = t};
  }

  std::uint32_t atoms(const CodecParams& p) const override { return p.k; }

  TrainedDictionary train(const HrdfSet& cluster, const CodecParams& p, std::uint64_t seed) const override {
    CpcaModel model = train_cpca(cluster, p.k, seed);
    // Components past the cluster's rank (zero eigenvalue) are an orthonormal completion whose
    // coefficients are zero: the first `rank` serve as well as all k.
    const auto rank = static_cast<std::uint32_t>(
        std::count_if(model.eigenvalues.begin(), model.eigenvalues.end(), [](double lambda) { return lambda > 0.0; }));
    return {std::move(model.dictionary), std::max(rank, 1u)};
  }

  std::vector<float> keep_atoms(std::span<const float> dictionary, const CodecParams& p, int m1, int m2,
                                std::uint32_t count) const override {
    const std::size_t m = static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2);
    count = std::min(count, p.k);
    std::vector<float> out(dictionary.begin(), dictionary.begin() + static_cast<std::ptrdiff_t>(m)); // the mean
    out.reserve(m * (count + 1));
    for (std::size_t a = 0; a < m; ++a) {
      const float* row = dictionary.data() + m + a * p.k; // V(alpha, 0..k-1)
      out.insert(out.end(), row, row + count);
    }
    return out;
  }

  HrdfCode encode(std::span<const float> dictionary, std::span<const float> hrdf, const CodecParams& p, int m1,
                  int m2) const override {
    const std::size_t m = static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2);
    if (hrdf.size() != m || dictionary.size() != m * (p.k + 1))
      throw std::invalid_argument(fmt::format("CPCA: encode got {} values and a {}-float dictionary, expected {} and {}",
                                              hrdf.size(), dictionary.size(), m, m * (p.k + 1)));
    HrdfCode code;
    code.coefficients.resize(p.k);
    std::vector<double> acc(p.k, 0.0);
    for (std::size_t a = 0; a < m; ++a) {
      const double centred = static_cast<double>(hrdf[a]) - dictionary[a];
      const float* vrow = dictionary.data() + m + a * p.k;
      for (std::uint32_t j = 0; j < p.k; ++j) acc[j] += centred * vrow[j];
    }
    // The stored basis is sqrt(m) V (storage scale): the projection onto it is sqrt(m) times
    // the orthonormal coefficient, which is stored divided by sqrt(m), so divide by m.
    const double m_inv = 1.0 / static_cast<double>(m);
    for (std::uint32_t j = 0; j < p.k; ++j) code.coefficients[j] = {j, static_cast<float>(acc[j] * m_inv)};
    return code;
  }

};

} // namespace

CpcaModel train_cpca(const HrdfSet& cluster, std::uint32_t k, std::uint64_t seed) {
  const auto nc = static_cast<Eigen::Index>(cluster.count());
  const auto m = static_cast<Eigen::Index>(cluster.hrdf_size());
  if (nc == 0) throw std::invalid_argument("CPCA: cannot train on an empty cluster");
  Matrix F(nc, m);
  for (Eigen::Index i = 0; i < nc; ++i)
    for (Eigen::Index a = 0; a < m; ++a) F(i, a) = cluster.values[static_cast<std::size_t>(i * m + a)];
  const Vector mean = F.colwise().mean().transpose();
  F.rowwise() -= mean.transpose();

  // The eigenvectors of the smaller Gram matrix, by Eigen's symmetric eigensolver (Householder
  // tridiagonalisation and implicit QR: orthonormal to machine precision); eigenvectors of
  // F F^T map to those of F^T F through v = F^T u / |F^T u|, with the same eigenvalues. Power
  // iteration with deflation (Chen et al. 2002), which this replaced, iterated each component
  // to 1 - |cos| < 1e-12 (up to 2000 products): the Figure 4 scene's CPCA encode (two objects,
  // tau 8, one thread) took 0.5 s with it and 0.3 s with the solver, at equal PSNR.
  const bool small_side = nc < m;
  const Matrix G = small_side ? Matrix(F * F.transpose()) : Matrix(F.transpose() * F);
  const Eigen::Index s = G.rows();
  const double scale = std::max(G.diagonal().maxCoeff(), 1e-300);
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(G);
  if (eigen.info() != Eigen::Success) throw std::runtime_error("CPCA: the eigensolver did not converge");

  Rng rng(seed);
  CpcaModel model;
  Matrix V(m, k); // principal directions, orthonormal
  Eigen::Index found = 0;
  // Largest first (the solver sorts ascending); eigenvalues at the rounding level of the
  // largest diagonal entry are the cluster's exhausted rank.
  for (Eigen::Index j = 0; j < std::min<Eigen::Index>(k, s); ++j) {
    const double lambda = eigen.eigenvalues()[s - 1 - j];
    if (lambda <= 1e-12 * scale) break;
    Vector v = small_side ? Vector(F.transpose() * eigen.eigenvectors().col(s - 1 - j)) : Vector(eigen.eigenvectors().col(s - 1 - j));
    orthogonalize(v, V, found);
    const double norm = v.norm();
    if (norm <= 0.0) break;
    V.col(found++) = v / norm;
    model.eigenvalues.push_back(lambda);
  }
  // Complete V to k orthonormal columns: their coefficients are ~0, but the layout and the
  // GPU path stay uniform.
  while (found < static_cast<Eigen::Index>(k)) {
    Vector v = random_vector(m, rng);
    orthogonalize(v, V, found);
    V.col(found++) = v.normalized();
    model.eigenvalues.push_back(0.0);
  }

  // Stored as sqrt(m) V so that coefficients are in radiance units (codec.h, storage scale).
  const double storage_scale = std::sqrt(static_cast<double>(m));
  model.dictionary.resize(static_cast<std::size_t>(m) * (k + 1));
  for (Eigen::Index a = 0; a < m; ++a) model.dictionary[static_cast<std::size_t>(a)] = static_cast<float>(mean[a]);
  for (Eigen::Index a = 0; a < m; ++a)
    for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(k); ++j)
      model.dictionary[static_cast<std::size_t>(m + a * k + j)] = static_cast<float>(storage_scale * V(a, j));
  return model;
}

const Codec& cpca_codec() {
  static const CpcaCodec codec;
  return codec;
}

} // namespace slf::cook
