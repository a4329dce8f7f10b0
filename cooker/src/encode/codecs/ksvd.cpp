// SPDX-License-Identifier: Apache-2.0
// K-SVD codec. based on: Aharon, Elad & Bruckstein 2006, Fig. 2 (the K-SVD iteration);
// Bryt & Elad 2008 (its use for compression); Rubinstein, Zibulevsky & Elad 2008, Algorithm 3
// (Batch-OMP with a precomputed Gram matrix and progressive Cholesky) and Section 4 (the
// rank-1 update by alternating least squares instead of a full SVD). The atom swap is this
// file's monotone variant of the atom replacement of Aharon et al. 2006, Section IV-E.
//
// Why the training error is non-increasing, in floating point (ksvd.h states the contract):
// the algorithm keeps, per training HRDF i, a code x_i, its residual r_i = y_i - D x_i and
// e_i = ||r_i||^2, and defines the total error as the sum of e_i in index order. Rounding is
// monotone, so that sum cannot grow unless some e_i grows.
//  - Sparse coding replaces (x_i, r_i) only by a candidate whose freshly computed error is
//    strictly smaller than e_i: no e_i grows. The least-squares refit on the previous support
//    is always a candidate, and in exact arithmetic it is never worse than the previous code,
//    which is what makes OMP's greediness harmless.
//  - The dictionary update of atom k changes the e_i of the HRDFs using k. In exact arithmetic
//    the new rank-1 term is at least as good as the old one (each alternating-least-squares
//    half-step is a minimisation, started from the current atom and coefficients); the update
//    is kept only if the total, summed again, did not grow, so rounding cannot break it.
//  - Re-seeding an unused atom changes no code, so no error; the atom swap (try_atom_swap) is
//    a trial on a copy of the state, kept only if the summed total is strictly smaller.
// The residuals are updated in place rather than recomputed as Y - DX, so they may drift from
// the exact residual by rounding (~1e-15 relative per step); the candidates' errors are
// computed from scratch, which keeps the drift from accumulating.
#include "slf/cook/encode/codecs/ksvd.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <fmt/format.h>

#include "slf/cook/common/random.h"

namespace slf::cook {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMajorFloat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// OMP stops once the residual energy is this fraction of ||y||^2 or less: far below what fp16
// coefficients can resolve, well above the cancellation error of the Batch-OMP energy update.
constexpr double kResidualTolerance = 1e-12;
// An atom whose squared distance from the span of the chosen atoms is below this (the new
// Cholesky pivot, for unit atoms) is treated as dependent: its least-squares coefficients would
// be huge and cancel, which fp16 storage cannot represent.
constexpr double kDependenceTolerance = 1e-8;
// A correlation |d_k^T r|^2 at or below this fraction of ||y||^2 is rounding noise.
constexpr double kCorrelationFloor = 1e-24;
// Power-method steps for a top singular pair (the rank-1 update, the principal residual
// direction), and the relative change of the singular value estimate that ends them early.
// Started from the current atom, the rank-1 update converges in a few steps; every step
// lowers the error anyway, so the cap only trades speed for precision.
constexpr int kMaxPowerSteps = 12;
constexpr double kPowerTolerance = 1e-10;
// Training stops once an iteration lowers the cluster's error by less than this fraction of it
// (else after ksvd_iterations), but not before kMinIterations, the fixed count this replaced: no
// cluster trains less than it did. Measured on the baked alpha 0.05 sphere (900 HRDFs, tau 8, 64 atoms, t = 16, Y): 25-45
// iterations on its large clusters, within about 0.1 dB of 300 iterations (docs/codecs.md,
// "K-SVD").
constexpr double kConvergedDecrease = 1e-3;
constexpr std::uint32_t kMinIterations = 10;

// A sparse code in double: atom ids and their coefficients, in selection order.
struct SparseCode {
  std::vector<Index> atoms;
  std::vector<double> values;
};

// Orthogonal matching pursuit on correlations alone (Rubinstein et al. 2008, Algorithm 3):
// alpha0 = D^T y, energy = ||y||^2, and gram_column(k, out) writes D^T d_k. The coefficients
// solve the normal equations through a Cholesky factor grown by one row per atom, and the
// residual energy is tracked as ||y||^2 - alpha0_I^T gamma_I (exact for least squares).
template <class GramColumn>
SparseCode omp(const VectorXd& alpha0, double energy, Index max_atoms, GramColumn&& gram_column) {
  SparseCode code;
  const Index k_count = alpha0.size();
  max_atoms = std::min(max_atoms, k_count);
  if (!(energy > 0.0) || max_atoms <= 0) return code;
  MatrixXd lower = MatrixXd::Zero(max_atoms, max_atoms); // L with L L^T = G(I, I)
  MatrixXd gram_chosen(k_count, max_atoms);              // G(:, I)
  std::vector<char> unavailable(static_cast<std::size_t>(k_count), 0);
  VectorXd alpha = alpha0;
  VectorXd gamma;
  Index n = 0;
  while (n < max_atoms) {
    Index best = -1;
    double best_abs = 0.0;
    for (Index k = 0; k < k_count; ++k) {
      const double a = std::abs(alpha[k]);
      if (!unavailable[static_cast<std::size_t>(k)] && a > best_abs) {
        best = k;
        best_abs = a;
      }
    }
    if (best < 0 || best_abs * best_abs <= kCorrelationFloor * energy) break;
    unavailable[static_cast<std::size_t>(best)] = 1;
    gram_column(best, gram_chosen.col(n));
    const double self = gram_chosen(best, n);
    VectorXd w(n);
    for (Index j = 0; j < n; ++j) w[j] = gram_chosen(code.atoms[static_cast<std::size_t>(j)], n);
    if (n > 0) lower.topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(w);
    const double pivot = self - w.squaredNorm();
    if (!(pivot > kDependenceTolerance * self)) continue; // in the span of the chosen atoms
    lower.row(n).head(n) = w.transpose();
    lower(n, n) = std::sqrt(pivot);
    code.atoms.push_back(best);
    ++n;
    VectorXd alpha0_chosen(n);
    for (Index j = 0; j < n; ++j) alpha0_chosen[j] = alpha0[code.atoms[static_cast<std::size_t>(j)]];
    const auto factor = lower.topLeftCorner(n, n);
    gamma = factor.triangularView<Eigen::Lower>().solve(alpha0_chosen);
    factor.transpose().triangularView<Eigen::Upper>().solveInPlace(gamma);
    alpha = alpha0;
    alpha.noalias() -= gram_chosen.leftCols(n) * gamma;
    if (energy - alpha0_chosen.dot(gamma) <= kResidualTolerance * energy) break;
  }
  code.values.assign(gamma.data(), gamma.data() + n);
  return code;
}

// r = y - D x, summed atom by atom in code order so that it is reproducible.
VectorXd residual_of(const MatrixXd& dictionary, const VectorXd& y, const SparseCode& code) {
  VectorXd r = y;
  for (std::size_t j = 0; j < code.atoms.size(); ++j) r -= code.values[j] * dictionary.col(code.atoms[j]);
  return r;
}

// Least-squares coefficients on a fixed support: G(S, S) x = alpha0(S). LDLT with pivoting
// copes with a singular G(S, S); a poor solution only loses the comparison in sparse_coding.
SparseCode refit(const MatrixXd& gram, const VectorXd& alpha0, const std::vector<Index>& support) {
  const Index s = static_cast<Index>(support.size());
  MatrixXd g(s, s);
  VectorXd b(s);
  for (Index a = 0; a < s; ++a) {
    b[a] = alpha0[support[static_cast<std::size_t>(a)]];
    for (Index c = 0; c < s; ++c) g(a, c) = gram(support[static_cast<std::size_t>(a)], support[static_cast<std::size_t>(c)]);
  }
  const VectorXd x = g.ldlt().solve(b);
  SparseCode code;
  code.atoms = support;
  code.values.assign(x.data(), x.data() + s);
  return code;
}

double total_of(const std::vector<double>& errors) {
  double sum = 0.0;
  for (double e : errors) sum += e; // in index order: the order the proof relies on
  return sum;
}

// A unit vector in a uniformly random direction (normalised Gaussian).
VectorXd random_unit_vector(Index m, Rng& rng) {
  VectorXd v(m);
  do {
    for (Index a = 0; a < m; ++a) v[a] = rng.normal();
  } while (!(v.norm() > 0.0));
  return v / v.norm();
}

// The training HRDFs, fixed during training.
struct TrainingData {
  MatrixXd y;                 // m x N, one HRDF per column
  std::vector<double> energy; // ||y_i||^2
};

// What training iterates on: the dictionary and, per HRDF, code, residual and error.
struct TrainingState {
  MatrixXd d; // m x K, unit-norm atoms
  std::vector<SparseCode> codes;
  MatrixXd r;                // m x N, y_i - D x_i
  std::vector<double> error; // ||r_i||^2
  double total = 0.0;        // total_of(error)
};

// Initial dictionary: K distinct training HRDFs (partial Fisher-Yates with Rng), normalised;
// random unit vectors for zero HRDFs and for the atoms a small cluster cannot fill.
MatrixXd initial_dictionary(const MatrixXd& y, Index atoms, Rng& rng) {
  const Index m = y.rows(), n = y.cols();
  std::vector<Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Index{0});
  MatrixXd d(m, atoms);
  for (Index k = 0; k < atoms; ++k) {
    if (k < n) {
      const std::size_t pick = static_cast<std::size_t>(k) + rng.below(static_cast<std::uint64_t>(n - k));
      std::swap(order[static_cast<std::size_t>(k)], order[pick]);
      const double norm = y.col(order[static_cast<std::size_t>(k)]).norm();
      if (norm > 0.0) {
        d.col(k) = y.col(order[static_cast<std::size_t>(k)]) / norm;
        continue;
      }
    }
    d.col(k) = random_unit_vector(m, rng);
  }
  return d;
}

// Plain OMP codes of every training HRDF in dictionary d, as omp_encode codes them (without the
// training's refits and previous codes): what the encoding would give with d, and the first
// candidate of sparse coding in d.
struct OmpFit {
  MatrixXd gram, alpha0; // D^T D and D^T Y, which the refits reuse
  std::vector<SparseCode> codes;
  std::vector<double> errors; // ||y_i - D x_i||^2
  double error = 0.0;         // their sum, in index order
};

OmpFit omp_fit(const TrainingData& data, const MatrixXd& d, Index t) {
  OmpFit out;
  out.gram = d.transpose() * d;
  out.alpha0 = d.transpose() * data.y;
  const auto gram_column = [&out](Index k, Eigen::Ref<VectorXd> col) { col = out.gram.col(k); };
  const std::size_t n = static_cast<std::size_t>(data.y.cols());
  out.codes.resize(n);
  out.errors.resize(n);
  for (Index i = 0; i < data.y.cols(); ++i) {
    const std::size_t iu = static_cast<std::size_t>(i);
    const VectorXd a0 = out.alpha0.col(i);
    out.codes[iu] = omp(a0, data.energy[iu], t, gram_column);
    out.errors[iu] = residual_of(d, data.y.col(i), out.codes[iu]).squaredNorm();
    out.error += out.errors[iu];
  }
  return out;
}

// Step 1 of Fig. 2: a new code per HRDF, kept only if strictly better (see the top comment):
// the least-squares refit on its previous support, then the OMP code of `fit`, which is
// omp_fit(data, s.d, t).
void sparse_coding(const TrainingData& data, TrainingState& s, const OmpFit& fit) {
  for (Index i = 0; i < data.y.cols(); ++i) {
    const std::size_t iu = static_cast<std::size_t>(i);
    const VectorXd yi = data.y.col(i);
    if (!s.codes[iu].atoms.empty()) {
      SparseCode candidate = refit(fit.gram, fit.alpha0.col(i), s.codes[iu].atoms);
      VectorXd r = residual_of(s.d, yi, candidate);
      if (const double e = r.squaredNorm(); e < s.error[iu]) {
        s.codes[iu] = std::move(candidate);
        s.r.col(i) = r;
        s.error[iu] = e;
      }
    }
    if (fit.errors[iu] < s.error[iu]) {
      s.codes[iu] = fit.codes[iu];
      s.r.col(i) = residual_of(s.d, yi, fit.codes[iu]);
      s.error[iu] = fit.errors[iu];
    }
  }
  s.total = total_of(s.error);
}

// The unit vector u maximising sum_i (u^T r_i)^2, the top left singular vector of R, by the
// power method from the worst residual: the one new direction that would help the most
// HRDFs at once. Empty when every residual is zero.
VectorXd principal_residual_direction(const TrainingState& s) {
  std::size_t worst = 0;
  for (std::size_t i = 1; i < s.error.size(); ++i)
    if (s.error[i] > s.error[worst]) worst = i;
  if (!(s.error[worst] > 0.0)) return {};
  VectorXd u = s.r.col(static_cast<Index>(worst)) / std::sqrt(s.error[worst]);
  double sigma = 0.0;
  for (int step = 0; step < kMaxPowerSteps; ++step) {
    const VectorXd v = s.r.transpose() * u;
    const VectorXd next = s.r * v;
    const double norm = next.norm();
    if (!(norm > 0.0)) break;
    u = next / norm;
    const bool converged = std::abs(norm - sigma) <= kPowerTolerance * norm;
    sigma = norm;
    if (converged) break;
  }
  return u;
}

// Escapes the local minimum where one atom straddles two true directions while another is
// nearly wasted (the failure Aharon et al. 2006, Section IV-E, counter by replacing atoms):
// the atom carrying the least coefficient energy, sum_i x_ik^2, is replaced by the principal
// residual direction; the HRDFs that used it are refitted on their remaining atoms, then all
// are re-coded. Unlike the usual heuristic it is a trial, kept only if the total error
// strictly drops, so the error stays non-increasing. Returns whether it was kept.
bool try_atom_swap(const TrainingData& data, TrainingState& s, Index t) {
  VectorXd candidate = principal_residual_direction(s);
  if (candidate.size() == 0) return false;
  std::vector<double> carried(static_cast<std::size_t>(s.d.cols()), 0.0);
  for (const SparseCode& c : s.codes)
    for (std::size_t j = 0; j < c.atoms.size(); ++j) carried[static_cast<std::size_t>(c.atoms[j])] += c.values[j] * c.values[j];
  const Index weakest = static_cast<Index>(std::min_element(carried.begin(), carried.end()) - carried.begin());

  TrainingState trial = s;
  trial.d.col(weakest) = candidate;
  const MatrixXd gram = trial.d.transpose() * trial.d;
  for (std::size_t i = 0; i < trial.codes.size(); ++i) {
    const std::vector<Index>& atoms = trial.codes[i].atoms;
    const auto it = std::find(atoms.begin(), atoms.end(), weakest);
    if (it == atoms.end()) continue; // D changed only in a column this code does not use
    std::vector<Index> support = atoms;
    support.erase(support.begin() + (it - atoms.begin()));
    const VectorXd yi = data.y.col(static_cast<Index>(i));
    SparseCode code = refit(gram, trial.d.transpose() * yi, support);
    trial.r.col(static_cast<Index>(i)) = residual_of(trial.d, yi, code);
    trial.error[i] = trial.r.col(static_cast<Index>(i)).squaredNorm();
    trial.codes[i] = std::move(code);
  }
  sparse_coding(data, trial, omp_fit(data, trial.d, t));
  if (!(trial.total < s.total)) return false;
  s = std::move(trial);
  return true;
}

// Aharon et al. 2006, Section IV-E: an atom no code uses gets the worst-represented HRDF's
// normalised residual, each HRDF serving once; its coefficients are all zero, so the error
// does not change, and the next sparse coding can use it.
std::uint32_t replace_unused_atoms(const TrainingData& data, TrainingState& s, Rng& rng) {
  std::vector<char> used(static_cast<std::size_t>(s.d.cols()), 0);
  for (const SparseCode& c : s.codes)
    for (Index k : c.atoms) used[static_cast<std::size_t>(k)] = 1;
  std::vector<char> served(s.codes.size(), 0);
  std::uint32_t replaced = 0;
  for (Index k = 0; k < s.d.cols(); ++k) {
    if (used[static_cast<std::size_t>(k)]) continue;
    std::size_t worst = s.codes.size();
    for (std::size_t i = 0; i < s.codes.size(); ++i) {
      if (served[i] || !(s.error[i] > kResidualTolerance * data.energy[i])) continue;
      if (worst == s.codes.size() || s.error[i] > s.error[worst]) worst = i;
    }
    if (worst < s.codes.size()) {
      served[worst] = 1;
      s.d.col(k) = s.r.col(static_cast<Index>(worst)) / std::sqrt(s.error[worst]);
    } else {
      s.d.col(k) = random_unit_vector(s.d.rows(), rng);
    }
    ++replaced;
  }
  return replaced;
}

// Step 2 of Fig. 2 for atom k: the restricted residual E = R_w + d_k x_w^T (m x |w|) gets its
// best rank-1 approximation d g^T, by alternating least squares from (d_k, x_w):
// d = E g / ||E g||, g = E^T d (the power method on E E^T). Kept if the total did not grow.
void update_atom(TrainingState& s, Index k, const std::vector<std::pair<std::size_t, std::size_t>>& users) {
  const Index w = static_cast<Index>(users.size());
  MatrixXd e(s.d.rows(), w);
  VectorXd g(w);
  for (Index j = 0; j < w; ++j) {
    const auto [i, slot] = users[static_cast<std::size_t>(j)];
    g[j] = s.codes[i].values[slot];
    e.col(j) = s.r.col(static_cast<Index>(i)) + g[j] * s.d.col(k);
  }
  VectorXd atom = s.d.col(k);
  double sigma = g.norm();
  for (int step = 0; step < kMaxPowerSteps; ++step) {
    const VectorXd u = e * g;
    const double norm = u.norm();
    if (!(norm > 0.0)) break;
    atom = u / norm;
    g.noalias() = e.transpose() * atom;
    const double next = g.norm();
    const bool converged = std::abs(next - sigma) <= kPowerTolerance * next;
    sigma = next;
    if (converged) break;
  }
  e.noalias() -= atom * g.transpose();
  std::vector<double> trial = s.error;
  for (Index j = 0; j < w; ++j) trial[users[static_cast<std::size_t>(j)].first] = e.col(j).squaredNorm();
  const double trial_total = total_of(trial);
  if (!(trial_total <= s.total)) return;
  s.d.col(k) = atom;
  for (Index j = 0; j < w; ++j) {
    const auto [i, slot] = users[static_cast<std::size_t>(j)];
    s.codes[i].values[slot] = g[j];
    s.r.col(static_cast<Index>(i)) = e.col(j);
  }
  s.error = std::move(trial);
  s.total = trial_total;
}

void dictionary_update(TrainingState& s) {
  // Supports stay fixed during the update, so who uses which atom is gathered once.
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> users(static_cast<std::size_t>(s.d.cols()));
  for (std::size_t i = 0; i < s.codes.size(); ++i)
    for (std::size_t slot = 0; slot < s.codes[i].atoms.size(); ++slot)
      users[static_cast<std::size_t>(s.codes[i].atoms[slot])].emplace_back(i, slot);
  for (Index k = 0; k < s.d.cols(); ++k)
    if (!users[static_cast<std::size_t>(k)].empty()) update_atom(s, k, users[static_cast<std::size_t>(k)]);
}

class KsvdCodec final : public Codec {
public:
  Method method() const override { return Method::ksvd; }

  void check(const CodecParams& params, int m1, int m2) const override {
    if (m1 <= 0 || m2 <= 0)
      throw std::invalid_argument(fmt::format("ksvd: angular resolution m1 x m2 = {} x {} must be positive", m1, m2));
    if (params.k == 0 || params.k > 65535)
      throw std::invalid_argument(
          fmt::format("ksvd: k (dictionary atoms) = {} is out of range [1, 65535]", params.k));
    const std::uint64_t m = static_cast<std::uint64_t>(m1) * static_cast<std::uint64_t>(m2);
    const std::uint64_t t_max = std::min<std::uint64_t>(params.k, m);
    if (params.t == 0 || params.t > t_max)
      throw std::invalid_argument(fmt::format(
          "ksvd: t (non-zero coefficients per HRDF) = {} is out of range [1, {}] (t <= k = {} and t <= m1*m2 = {})",
          params.t, t_max, params.k, m));
  }

  // k atoms (default max(64, 2 t), the paper's 64), t <= k coefficients: where t is not given
  // but k is, t follows k (`--exemplars 4` alone must not ask 32 coefficients of 4 atoms).
  CodecParams resolve(const CodecRequest& r) const override {
    const std::uint32_t t = r.t ? *r.t : r.k ? std::min(r.default_t, *r.k) : r.default_t;
    return {.k = r.k.value_or(std::max(kDefaultAtoms, 2 * t)), .t = t};
  }

  std::uint32_t atoms(const CodecParams& params) const override { return params.k; }

  TrainedDictionary train(const HrdfSet& cluster, const CodecParams& params, std::uint64_t seed) const override {
    return train_ksvd(cluster, params, seed, nullptr);
  }

  std::vector<float> keep_atoms(std::span<const float> dictionary, const CodecParams& params, int m1, int m2,
                                std::uint32_t count) const override {
    const std::size_t m = static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2);
    count = std::min(count, params.k);
    std::vector<float> out;
    out.reserve(m * count);
    for (std::size_t a = 0; a < m; ++a) {
      const float* row = dictionary.data() + a * params.k; // D(alpha, 0..k-1)
      out.insert(out.end(), row, row + count);
    }
    return out;
  }

  HrdfCode encode(std::span<const float> dictionary, std::span<const float> hrdf, const CodecParams& params, int m1,
                  int m2) const override {
    const std::size_t m = static_cast<std::size_t>(m1) * static_cast<std::size_t>(m2);
    if (hrdf.size() != m)
      throw std::invalid_argument(fmt::format("ksvd: encode got {} HRDF values, expected m1*m2 = {}", hrdf.size(), m));
    // t may exceed k here: encode_plane keeps only the atoms the plane's clusters use.
    return omp_encode(dictionary, params.k, hrdf, std::min(params.t, params.k));
  }

};

} // namespace

const Codec& ksvd_codec() {
  static const KsvdCodec codec;
  return codec;
}

TrainedDictionary train_ksvd(const HrdfSet& cluster, const CodecParams& params, std::uint64_t seed,
                             KsvdTrace* trace) {
  ksvd_codec().check(params, cluster.m1, cluster.m2);
  const std::size_t m = cluster.hrdf_size();
  if (cluster.values.empty() || cluster.values.size() % m != 0)
    throw std::invalid_argument(fmt::format(
        "ksvd: training set of {} values is not a positive multiple of m1*m2 = {}", cluster.values.size(), m));
  const Index mi = static_cast<Index>(m), n = static_cast<Index>(cluster.count()), atoms = params.k;

  TrainingData data;
  // Copied into Eigen-owned storage: aligned the same way on every run, so Eigen's vectorised
  // sums take the same order and the result is bit-identical (a Map over the caller's memory
  // could start at any alignment).
  data.y = Eigen::Map<const RowMajorFloat>(cluster.values.data(), n, mi).transpose().cast<double>();
  data.energy.resize(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) data.energy[static_cast<std::size_t>(i)] = data.y.col(i).squaredNorm();
  Rng rng(seed);
  TrainingState s;
  s.d = initial_dictionary(data.y, atoms, rng);
  s.codes.resize(static_cast<std::size_t>(n));
  s.r = data.y; // every x_i = 0
  s.error = data.energy;
  s.total = total_of(s.error);

  KsvdTrace local;
  const Index t = static_cast<Index>(params.t);
  // The training error never grows, but what plain OMP gives with the dictionary (the encoding)
  // can, as the training's codes (the best of OMP, a refit and the previous code) drift from what
  // OMP would choose: on the baked rough (alpha 0.5) Figure 4 sphere, 100 iterations encoded
  // 0.85 dB worse than 10. So every iteration's dictionary is measured as the encoding will use
  // it, and the best one is kept (the initial one included).
  // The OMP fit of the dictionary an iteration ends with is also the next sparse coding's.
  OmpFit fit = omp_fit(data, s.d, t);
  double best_error = fit.error;
  MatrixXd best_d = s.d;
  std::vector<SparseCode> best_codes = fit.codes;
  for (std::uint32_t iteration = 0; iteration < params.ksvd_iterations; ++iteration) {
    const double before = s.total;
    sparse_coding(data, s, fit);
    if (try_atom_swap(data, s, t)) ++local.swapped_atoms;
    local.replaced_atoms += replace_unused_atoms(data, s, rng);
    dictionary_update(s);
    local.error_per_iteration.push_back(s.total);
    fit = omp_fit(data, s.d, t);
    local.encoding_error_per_iteration.push_back(fit.error);
    if (fit.error < best_error) {
      best_error = fit.error;
      best_d = s.d;
      best_codes = fit.codes;
      local.best_iteration = iteration + 1;
    }
    // The training error never grows (above); once it is zero there is nothing left to gain.
    if (s.total == 0.0 || (iteration + 1 >= kMinIterations && !(before - s.total > kConvergedDecrease * before))) {
      local.converged = true;
      break;
    }
  }
  if (trace) *trace = std::move(local);

  // Ordered by use: the atoms that the cluster's OMP codes use, most used first, then the
  // rest. An atom no code uses can go without changing any code (OMP never selects it), so a
  // cluster of few distinct HRDFs needs few atoms (Codec::train).
  s.d = best_d;
  std::vector<std::size_t> uses(static_cast<std::size_t>(atoms), 0);
  for (const SparseCode& c : best_codes)
    for (Index k : c.atoms) ++uses[static_cast<std::size_t>(k)];
  std::vector<Index> order(static_cast<std::size_t>(atoms));
  std::iota(order.begin(), order.end(), Index{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](Index a, Index b) { return uses[static_cast<std::size_t>(a)] > uses[static_cast<std::size_t>(b)]; });
  TrainedDictionary out;
  out.useful = static_cast<std::uint32_t>(std::max<std::ptrdiff_t>(
      1, std::count_if(uses.begin(), uses.end(), [](std::size_t u) { return u > 0; })));
  // Unit atoms stored as sqrt(m) d, so that coefficients are in radiance units (codec.h); OMP
  // is invariant to the atoms' common scale except for the coefficients' 1 / sqrt(m).
  const double scale = std::sqrt(static_cast<double>(m));
  MatrixXd ordered(mi, atoms);
  for (Index k = 0; k < atoms; ++k) ordered.col(k) = scale * s.d.col(order[static_cast<std::size_t>(k)]);
  out.values.resize(m * static_cast<std::size_t>(atoms));
  Eigen::Map<RowMajorFloat>(out.values.data(), mi, atoms) = ordered.cast<float>();
  return out;
}

HrdfCode omp_encode(std::span<const float> dictionary, std::uint32_t atoms, std::span<const float> hrdf,
                    std::uint32_t t) {
  const std::size_t m = hrdf.size();
  if (dictionary.size() != m * atoms)
    throw std::invalid_argument(fmt::format("ksvd: dictionary of {} values, expected m1*m2 * k = {} * {}",
                                            dictionary.size(), m, atoms));
  HrdfCode out;
  if (m == 0 || atoms == 0) return out;
  const Index mi = static_cast<Index>(m), k = static_cast<Index>(atoms);
  // Eigen-owned copies, for the same reason as in train_ksvd.
  const MatrixXd d = Eigen::Map<const RowMajorFloat>(dictionary.data(), mi, k).cast<double>();
  const VectorXd y = Eigen::Map<const Eigen::VectorXf>(hrdf.data(), mi).cast<double>();
  const VectorXd alpha0 = d.transpose() * y;
  // Only the chosen atoms' Gram columns are needed: t of K, computed on demand.
  const auto gram_column = [&d](Index atom, Eigen::Ref<VectorXd> col) { col.noalias() = d.transpose() * d.col(atom); };
  const SparseCode code = omp(alpha0, y.squaredNorm(), static_cast<Index>(t), gram_column);

  for (std::size_t j = 0; j < code.atoms.size(); ++j) {
    const float value = static_cast<float>(code.values[j]);
    if (value != 0.0f) out.coefficients.push_back({static_cast<std::uint32_t>(code.atoms[j]), value});
  }
  std::sort(out.coefficients.begin(), out.coefficients.end(), [](const Coefficient& a, const Coefficient& b) {
    const float ma = std::abs(a.value), mb = std::abs(b.value);
    return ma != mb ? ma > mb : a.index < b.index;
  });
  return out;
}

} // namespace slf::cook
