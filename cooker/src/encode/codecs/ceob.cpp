// SPDX-License-Identifier: Apache-2.0
// CEOB codec. based on: Miandji et al. 2013, Section 4, Eq. 1 (energy), Eq. 2 (updates) and
// Eq. 4 (reconstruction); Gurumoorthy et al. 2010 for the derivation of the updates.
#include "slf/cook/encode/codecs/ceob.h"

#include <algorithm>
#include <array>
#include <bit>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <list>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/gtc/packing.hpp>
#include <xxhash.h>

#include "slf/cook/cluster/kmeans.h"
#include "slf/cook/common/random.h"
#include "slf/cook/encode/codecs/singular_bases.h"
#include "slf/core/encoded_plane.h"
#include "slf/format/slf_format.h"
#include "ceob_anneal_file.h"

namespace slf::cook {
namespace {

using Matrix = Eigen::MatrixXd;
using MatrixF = Eigen::MatrixXf;
using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Annealing schedule. beta is expressed relative to the mean HRDF energy so the schedule
// does not depend on the data's units. One sweep of the four updates per beta, then the
// refinement: on the Figure 4 sphere up to four sweeps per beta (until the free energy settled
// to 1e-3) followed by the refinement gave 0.56 dB more Y for 2.2x the encode time (a prototype
// with 8 refinement sweeps: 56.41 dB in 7.85 s, against 55.85 dB in 3.62 s; docs/codecs.md,
// "Refinement on the whole cluster").
constexpr double kBetaStart = 0.5;
constexpr double kBetaGrowth = 2.0;
constexpr int kMaxLevels = 48;
constexpr double kNegligibleMembership = 1e-9;
// The refinement (refine) stops when a sweep lowers the cluster's error by less than this
// fraction, or after kMaxRefineSweeps sweeps.
constexpr double kRefineTolerance = 1e-4;
constexpr int kMaxRefineSweeps = 32;
constexpr int kReassignEvery = 4;

// One exemplar pair. The projections (the bulk of the work) run in float on uf/vf; the
// Procrustes updates accumulate and factor in double.
struct Exemplar {
  Matrix u; // m1 x m1
  Matrix v; // m2 x m2
  MatrixF uf, vf;
  void refresh() {
    uf = u.cast<float>();
    vf = v.cast<float>();
  }
};

// A t-sparse coefficient matrix: the kept entries of U^T H V.
struct SparseS {
  std::vector<int> row, col;
  std::vector<double> value;
  double kept_energy = 0.0; // sum of value^2
};

// A random orthogonal matrix: Q of the QR decomposition of a Gaussian matrix.
Matrix random_orthogonal(int size, Rng& rng) {
  Matrix g(size, size);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) g(i, j) = rng.normal();
  Eigen::HouseholderQR<Matrix> qr(g);
  return qr.householderQ() * Matrix::Identity(size, size);
}

// Keeps the t largest-magnitude entries of p (ties: lower row-major position first), as S,
// in `s` (whose storage is reused: training calls this n k times a sweep).
//
// Selection runs for every projection of training and encoding (a heap over the positions was a
// quarter of CEOB's encoding time), so it first narrows the entries down to a few candidates
// that surely hold the t largest, then sorts only those by (magnitude descending, position
// ascending) and keeps t: the same set and order as selecting over all of them.
// - The candidates are the entries at least as large as a lower bound on the t-th largest
//   magnitude. The smallest magnitude at the t positions `s` held before is one: they are t
//   distinct entries of p, whatever call they came from, and in training they are the same
//   HRDF's and pair's a sweep earlier, whose support rarely changes, so the bound is tight.
// - Without such positions, or where the bound leaves too many candidates, a histogram of the
//   magnitudes' float exponents (a non-negative float's bits order as the float does) finds,
//   from the top, the exponent bin that holds the t-th largest, and the candidates are the
//   entries at or above it: fewer than t above it, and that bin (a factor of two in magnitude).
void sparsify(const MatrixF& p, std::uint32_t t, SparseS& s) {
  const int rows = static_cast<int>(p.rows()), cols = static_cast<int>(p.cols());
  const int count = rows * cols;
  const int keep = std::min<int>(static_cast<int>(t), count);
  const float* values = p.data(); // column-major
  const auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v) & 0x7fffffffu; }; // |v|, ordered as |v|
  // A candidate as one integer that orders as (magnitude descending, row-major position
  // ascending): sorting these needs no lookups.
  const auto candidate = [](std::uint32_t magnitude, int pos) {
    return (std::uint64_t{0x7fffffffu - magnitude} << 32) | static_cast<std::uint32_t>(pos);
  };
  thread_local std::vector<std::uint64_t> chosen;
  chosen.clear();
  if (keep > 0) {
    // The entries at or above `floor`, unless there are more than `most`.
    const auto gather = [&](std::uint32_t floor, std::size_t most) {
      chosen.clear();
      for (int c = 0; c < cols; ++c)
        for (int r = 0; r < rows; ++r)
          if (const std::uint32_t b = bits(values[c * rows + r]); b >= floor) {
            if (chosen.size() == most) return false;
            chosen.push_back(candidate(b, r * cols + c));
          }
      return true;
    };
    bool narrowed = false;
    if (s.row.size() == static_cast<std::size_t>(keep) && s.col.size() == s.row.size()) {
      std::uint32_t floor = UINT32_MAX;
      bool inside = true;
      for (std::size_t j = 0; j < s.row.size() && inside; ++j) {
        inside = s.row[j] >= 0 && s.row[j] < rows && s.col[j] >= 0 && s.col[j] < cols;
        if (inside) floor = std::min(floor, bits(p(s.row[j], s.col[j])));
      }
      if (inside) narrowed = gather(floor, 4 * static_cast<std::size_t>(keep));
    }
    if (!narrowed) {
      // Four histograms, filled in turn: increments of one bin back to back would wait on each
      // other (most entries share a few small exponents).
      std::array<std::array<std::uint32_t, 256>, 4> bins{}; // 32 bits: an HRDF may have 4096^2 values
      std::uint32_t highest = 0;
      int f = 0;
      for (; f + 4 <= count; f += 4)
        for (int l = 0; l < 4; ++l) {
          const std::uint32_t b = bits(values[f + l]);
          highest = std::max(highest, b);
          ++bins[static_cast<std::size_t>(l)][b >> 23];
        }
      for (; f < count; ++f) {
        const std::uint32_t b = bits(values[f]);
        highest = std::max(highest, b);
        ++bins[0][b >> 23];
      }
      int bin = static_cast<int>(highest >> 23) + 1;
      std::uint32_t above = 0;
      while (above < static_cast<std::uint32_t>(keep) && bin > 0) { // at bin 0 (zeros, denormals) all entries are counted
        --bin;
        for (const auto& h : bins) above += h[static_cast<std::size_t>(bin)];
      }
      gather(static_cast<std::uint32_t>(bin) << 23, static_cast<std::size_t>(count));
    }
    if (chosen.size() > static_cast<std::size_t>(keep)) {
      std::nth_element(chosen.begin(), chosen.begin() + keep - 1, chosen.end());
      chosen.resize(static_cast<std::size_t>(keep));
    }
    std::sort(chosen.begin(), chosen.end());
  }
  s.row.resize(static_cast<std::size_t>(keep));
  s.col.resize(static_cast<std::size_t>(keep));
  s.value.resize(static_cast<std::size_t>(keep));
  s.kept_energy = 0.0;
  for (int j = 0; j < keep; ++j) {
    const auto f = static_cast<int>(chosen[static_cast<std::size_t>(j)] & 0xffffffffu);
    const auto jj = static_cast<std::size_t>(j);
    s.row[jj] = f / cols;
    s.col[jj] = f % cols;
    s.value[jj] = static_cast<double>(p(f / cols, f % cols));
    s.kept_energy += s.value[jj] * s.value[jj];
  }
}

// ||H - U S V^T||^2 for any S (not only the projection's own entries).
double reconstruction_energy(const Matrix& h, const Exemplar& e, const SparseS& s) {
  Matrix r = h;
  for (std::size_t j = 0; j < s.value.size(); ++j) r.noalias() -= s.value[j] * e.u.col(s.row[j]) * e.v.col(s.col[j]).transpose();
  return r.squaredNorm();
}

struct Trainer {
  const std::vector<Matrix>& h;   // training HRDFs, m1 x m2
  const std::vector<MatrixF>& hf; // the same in float, for the projections
  std::uint32_t t;
  std::vector<Exemplar> ex;
  std::vector<std::vector<SparseS>> s; // [i][a]
  Matrix energy;                       // E_ia
  Matrix membership;                   // M_ia
  std::vector<double> norm2;           // ||H_i||^2
  double beta = 0.0;

  std::size_t n() const { return h.size(); }
  std::size_t k() const { return ex.size(); }

  // The updates split over HRDFs (S) or exemplars (U, V) across threads: every (i, a) or a is
  // computed alone, by the same operations whichever thread runs it, so training gives the same
  // bits on any number of threads. A cluster is one task of encode_plane's loop, so without this
  // an object clustered as one (the paper's ring) trained on one core.

  // S update for every (i, a), then E_ia by Parseval: ||H||^2 - ||S||^2 (the dropped
  // coefficients' energy), exact because S holds projection entries and U, V are orthogonal.
  void update_s() {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        for (std::size_t a = 0; a < k(); ++a) {
          const MatrixF p = ex[a].uf.transpose() * hf[i] * ex[a].vf;
          sparsify(p, t, s[i][a]);
          energy(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(a)) = std::max(0.0, norm2[i] - s[i][a].kept_energy);
        }
      }
    });
  }

  // U_a = polar(Y_a), Y_a = sum_i M_ia H_i V_a S_ia^T (Eq. 2).
  void update_u() {
    tbb::parallel_for(std::size_t{0}, k(), [&](std::size_t a) {
      Matrix y = Matrix::Zero(ex[a].u.rows(), ex[a].u.cols());
      for (std::size_t i = 0; i < n(); ++i) {
        const double w = membership(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(a));
        if (w < kNegligibleMembership) continue;
        const SparseS& si = s[i][a];
        for (std::size_t j = 0; j < si.value.size(); ++j)
          y.col(si.row[j]).noalias() += (w * si.value[j]) * (h[i] * ex[a].v.col(si.col[j]));
      }
      if (y.squaredNorm() > 0.0) ex[a].u = polar_factor(y);
      ex[a].refresh();
    });
  }

  // V_a = polar(Z_a), Z_a = sum_i M_ia H_i^T U_a S_ia (Eq. 2).
  void update_v() {
    tbb::parallel_for(std::size_t{0}, k(), [&](std::size_t a) {
      Matrix z = Matrix::Zero(ex[a].v.rows(), ex[a].v.cols());
      for (std::size_t i = 0; i < n(); ++i) {
        const double w = membership(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(a));
        if (w < kNegligibleMembership) continue;
        const SparseS& si = s[i][a];
        for (std::size_t j = 0; j < si.value.size(); ++j)
          z.col(si.col[j]).noalias() += (w * si.value[j]) * (h[i].transpose() * ex[a].u.col(si.row[j]));
      }
      if (z.squaredNorm() > 0.0) ex[a].v = polar_factor(z);
      ex[a].refresh();
    });
  }

  // M_ia = 1 / sum_b exp(beta (E_ia - E_ib)) (Eq. 2), evaluated as a shifted softmax.
  void update_m() {
    for (Eigen::Index i = 0; i < membership.rows(); ++i) {
      const double lowest = energy.row(i).minCoeff();
      double total = 0.0;
      for (Eigen::Index a = 0; a < membership.cols(); ++a) total += membership(i, a) = std::exp(-beta * (energy(i, a) - lowest));
      membership.row(i) /= total;
    }
  }

  // The free energy with E recomputed from the current U, S, V (used when recording).
  double free_energy_exact() const {
    double f = 0.0;
    for (std::size_t i = 0; i < n(); ++i)
      for (std::size_t a = 0; a < k(); ++a) {
        const double w = membership(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(a));
        f += w * reconstruction_energy(h[i], ex[a], s[i][a]);
        if (w > 0.0) f += w * std::log(w) / beta;
      }
    return f;
  }

  // The free energy from the cached E (valid right after update_s).
  double free_energy_cached() const {
    double f = 0.0;
    for (Eigen::Index i = 0; i < membership.rows(); ++i)
      for (Eigen::Index a = 0; a < membership.cols(); ++a) {
        const double w = membership(i, a);
        f += w * energy(i, a);
        if (w > 0.0) f += w * std::log(w) / beta;
      }
    return f;
  }

  double binariness() const {
    return (membership.array() - membership.array().round()).square().sum() / static_cast<double>(n());
  }
};

// The refinement after annealing (not in the paper): the beta -> infinity limit of Eq. 1-2 on
// the whole cluster, where annealing saw only its training subset. Every HRDF (less `mu`) is
// wholly in the pair whose t-sparse projection leaves the least error (M binary), then each
// pair is refitted to its own HRDFs by the same Procrustes updates (U, then V with the new U,
// weights 1). Each step minimises E = sum_i min_a ||H_i - U_a S_ia V_a^T||^2 over its block,
// so E never grows in exact arithmetic; a sweep whose E did grow (rounding) is undone. It stops
// when a sweep that reassigned every HRDF gains less than kRefineTolerance of E, or after
// kMaxRefineSweeps.
//
// Why: pairs annealed on half of a cluster fit the other half markedly worse (training on all
// of the Figure 4 sphere's clusters instead of half gains 2.5 dB of Y, at 1.6x the time). With
// binary memberships a pair's update reads only its own HRDFs, so the refinement is cheap; with
// one sweep per beta it took the sphere's Y from 54.58 to 55.85 dB while its encode fell from
// 6.08 to 3.62 s (docs/codecs.md, "Refinement on the whole cluster"). The assignment runs on
// threads over the HRDFs and each pair's update on its own thread, every sum in HRDF order: the
// same bits on any number of threads.
void refine(std::vector<Exemplar>& ex, const HrdfSet& cluster, std::span<const float> mu, std::uint32_t t,
            CeobTrace& out) {
  const int m1 = cluster.m1, m2 = cluster.m2;
  const std::size_t n = cluster.count(), k = ex.size();
  const Eigen::Map<const RowMatrixF> mean(mu.data(), m1, m2);
  const auto centred = [&](std::size_t i) -> MatrixF {
    return Eigen::Map<const RowMatrixF>(cluster.hrdf(i).data(), m1, m2) - mean;
  };
  std::vector<SparseS> fit(n); // each HRDF's projection on its pair, t-sparse
  std::vector<std::size_t> pair(n);
  std::vector<double> error(n), norm2(n); // norm2: ||H_i - mu||^2, fixed
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { norm2[i] = centred(i).cast<double>().squaredNorm(); });
  // The S update, and with `reassign` the assignment (every pair tried, the HRDF's own first;
  // else only its own, which is exact for S at a fixed assignment and costs 1/k); returns E.
  // The own pair's projection goes straight into fit[i], whose positions from the last sweep
  // bound its selection (sparsify).
  const auto assign = [&](bool reassign) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
      SparseS candidate;
      const auto project = [&](std::size_t i, std::size_t a, const MatrixF& h, SparseS& into) {
        sparsify(MatrixF(ex[a].uf.transpose() * h * ex[a].vf), t, into);
        return std::max(0.0, norm2[i] - into.kept_energy); // Parseval, as update_s
      };
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const MatrixF h = centred(i);
        const std::size_t own = pair[i];
        error[i] = project(i, own, h, fit[i]);
        if (!reassign) continue;
        for (std::size_t a = 0; a < k; ++a) {
          if (a == own) continue;
          const double e = project(i, a, h, candidate);
          if (e < error[i] || (e == error[i] && a < pair[i])) { // ties: the lower pair, as trying them in order
            error[i] = e;
            pair[i] = a;
            std::swap(fit[i], candidate);
          }
        }
      }
    });
    return std::accumulate(error.begin(), error.end(), 0.0);
  };
  double e = assign(true);
  out.refine_before = out.refine_after = e;
  std::vector<std::vector<std::size_t>> members(k);
  bool reassign = false;
  for (int sweep = 0; sweep < kMaxRefineSweeps && e > 0.0; ++sweep) {
    for (auto& m : members) m.clear();
    for (std::size_t i = 0; i < n; ++i) members[pair[i]].push_back(i);
    const std::vector<Exemplar> previous = ex;
    tbb::parallel_for(std::size_t{0}, k, [&](std::size_t a) {
      if (members[a].empty()) return;
      Matrix y = Matrix::Zero(m1, m1); // Y_a = sum_i H_i V_a S_ia^T (Eq. 2, M_ia = 1)
      for (std::size_t i : members[a]) {
        const Matrix h = centred(i).cast<double>();
        const SparseS& s = fit[i];
        for (std::size_t j = 0; j < s.value.size(); ++j) y.col(s.row[j]).noalias() += s.value[j] * (h * ex[a].v.col(s.col[j]));
      }
      if (y.squaredNorm() > 0.0) ex[a].u = polar_factor(y);
      Matrix z = Matrix::Zero(m2, m2); // Z_a = sum_i H_i^T U_a S_ia
      for (std::size_t i : members[a]) {
        const Matrix h = centred(i).cast<double>();
        const SparseS& s = fit[i];
        for (std::size_t j = 0; j < s.value.size(); ++j)
          z.col(s.col[j]).noalias() += s.value[j] * (h.transpose() * ex[a].u.col(s.row[j]));
      }
      if (z.squaredNorm() > 0.0) ex[a].v = polar_factor(z);
      ex[a].refresh();
    });
    // HRDFs change pairs rarely once annealed: they are reassigned every kReassignEvery sweeps,
    // and after a sweep that gained too little at a fixed assignment.
    reassign = reassign || sweep % kReassignEvery == kReassignEvery - 1;
    const double next = assign(reassign);
    ++out.refine_sweeps;
    const bool gained = next < e;
    if (gained) {
      const double gain = (e - next) / e;
      e = out.refine_after = next;
      if (gain >= kRefineTolerance) {
        reassign = false;
        continue;
      }
    } else {
      ex = previous; // no gain (rounding): the pairs before this sweep
    }
    if (reassign) {
      out.refine_converged = true;
      break;
    }
    // Too little gain at a fixed assignment: the next sweep reassigns, from the fits of the pairs
    // kept. Where the sweep was undone and reassigning them moves no HRDF, the next sweep would
    // repeat the undone one exactly: done.
    if (!gained) {
      const std::vector<std::size_t> before = pair;
      e = out.refine_after = assign(true);
      if (pair == before) {
        out.refine_converged = true;
        break;
      }
    }
    reassign = true;
  }
  if (e == 0.0) out.refine_converged = true;
}

// The stored layout: the cluster mean, then each pair as sqrt(m1) U then sqrt(m2) V (codec.h,
// "storage scale"), so that a coefficient is S / sqrt(m1 m2), in radiance units.
std::vector<float> pack_dictionary(std::span<const float> mean, const std::vector<Exemplar>& ex) {
  std::vector<float> out(mean.begin(), mean.end());
  for (const Exemplar& e : ex) {
    for (const Matrix* m : {&e.u, &e.v}) {
      const double scale = std::sqrt(static_cast<double>(m->rows()));
      for (Eigen::Index r = 0; r < m->rows(); ++r)
        for (Eigen::Index c = 0; c < m->cols(); ++c) out.push_back(static_cast<float>(scale * (*m)(r, c)));
    }
  }
  return out;
}

std::size_t pair_size(int m1, int m2) { return CeobLayout{m1, m2}.pair_floats(); }

// An HRDF's fit to one stored exemplar pair: the sparsest prefix of its coefficients (in
// descending magnitude) whose dropped energy fits the budget, at most t long.
struct ExemplarFit {
  SparseS all;           // the t largest coefficients, in radiance units
  std::size_t count = 0; // the prefix kept
  double error = 0.0;    // squared error of that prefix (Parseval estimate)
};

// What encoding one HRDF needs, computed once for all its exemplar fits.
struct HrdfTarget {
  RowMatrixF h;        // the HRDF less its cluster's mean: what the exemplar pair encodes
  double total = 0.0;  // ||H - mu||^2
  double budget = 0.0; // epsilon's squared-error budget: m (epsilon peak)^2
};

HrdfTarget target_of(std::span<const float> hrdf, std::span<const float> mean, const CodecParams& p, int m1, int m2) {
  const Eigen::Map<const RowMatrixF> h(hrdf.data(), m1, m2), mu(mean.data(), m1, m2);
  const double m = static_cast<double>(m1) * m2;
  RowMatrixF r = h - mu;
  const double total = r.cast<double>().squaredNorm();
  return {std::move(r), total, m * p.epsilon * p.epsilon * p.peak * p.peak};
}

// A dictionary's parts (encoded_plane.h): the mean (m values), then the pairs.
std::span<const float> mean_of(std::span<const float> dictionary, int m1, int m2) {
  return dictionary.first(CeobLayout{m1, m2}.mean_floats());
}
std::span<const float> pairs_of(std::span<const float> dictionary, int m1, int m2) {
  return dictionary.subspan(CeobLayout{m1, m2}.mean_floats());
}

ExemplarFit fit_exemplar(const float* pair, const HrdfTarget& target, const CodecParams& p, int m1, int m2) {
  const Eigen::Map<const RowMatrixF> u(pair, m1, m1);
  const Eigen::Map<const RowMatrixF> v(pair + CeobLayout{m1, m2}.u_floats(), m2, m2);
  const auto m = static_cast<float>(m1 * m2);
  // S = U^T H V with U, V orthonormal; the stored pair is scaled by sqrt(m1), sqrt(m2), so
  // its projection is m S and the stored coefficient S / sqrt(m) is that divided by m.
  const MatrixF proj = (u.transpose() * target.h * v) / m;
  ExemplarFit fit;
  const std::size_t cap = std::min<std::size_t>(p.t, static_cast<std::size_t>(m1) * m2);
  sparsify(proj, static_cast<std::uint32_t>(cap), fit.all);
  // Greedy nullification: with the coefficients sorted by magnitude, dropping the smallest
  // ones costs exactly their squares (Parseval, m times the stored squares). Without a
  // threshold every non-zero is kept (up to t): the estimate, which rounding biases, must not
  // cut the prefix short where the caller asked for t coefficients.
  double kept = 0.0;
  fit.error = target.total;
  while (fit.count < cap && (target.budget == 0.0 || fit.error > target.budget) && fit.all.value[fit.count] != 0.0) {
    kept += static_cast<double>(m) * fit.all.value[fit.count] * fit.all.value[fit.count];
    ++fit.count;
    fit.error = std::max(0.0, target.total - kept);
  }
  return fit;
}

float stored_value(double v, const CodecParams& p) {
  const auto f = static_cast<float>(v);
  return p.storage_fp16 ? glm::unpackHalf1x16(glm::packHalf1x16(f)) : f;
}

// ||H - sum_j s_j U(:, r_j) V(:, c_j)^T||^2 for the first `count` coefficients of `fit`, with
// the values as they will be stored: the real error, where Parseval only estimates it.
double exact_error(const float* pair, const HrdfTarget& target, const ExemplarFit& fit, std::size_t count,
                   const CodecParams& p, int m1, int m2) {
  const Eigen::Map<const RowMatrixF> u(pair, m1, m1);
  const Eigen::Map<const RowMatrixF> v(pair + CeobLayout{m1, m2}.u_floats(), m2, m2);
  Matrix residual = target.h.cast<double>();
  for (std::size_t j = 0; j < count; ++j)
    residual.noalias() -= static_cast<double>(stored_value(fit.all.value[j], p)) * u.col(fit.all.row[j]).cast<double>() *
                          v.col(fit.all.col[j]).cast<double>().transpose();
  return residual.squaredNorm();
}

// Fits of one HRDF to each of the first `k` pairs of `dictionary`.
std::vector<ExemplarFit> fit_all(std::span<const float> dictionary, std::uint32_t k, const HrdfTarget& target,
                                 const CodecParams& p, int m1, int m2) {
  std::vector<ExemplarFit> fits;
  fits.reserve(k);
  for (std::uint32_t a = 0; a < k; ++a) fits.push_back(fit_exemplar(dictionary.data() + pair_size(m1, m2) * a, target, p, m1, m2));
  return fits;
}

// The index of the best fit: fewest coefficients, then least error (ties: lower index).
std::size_t best_fit(const std::vector<ExemplarFit>& fits) {
  std::size_t best = 0;
  for (std::size_t a = 1; a < fits.size(); ++a)
    if (fits[a].count < fits[best].count || (fits[a].count == fits[best].count && fits[a].error < fits[best].error)) best = a;
  return best;
}

// Two exemplars whose errors on an HRDF differ by less than this fraction of its energy
// (2^-20, about 1e-6) are interchangeable: that is the order of the error fp16 storage itself
// adds (5e-7 of the energy measured on a lobe HRDF at 16 x 8; degenerate_cluster_test). On
// the emitters of emissive_scene_test it keeps one exemplar where four cost 2.1 times the
// bytes for 0.5 dB.
constexpr double kInterchangeable = 1.0 / (1024.0 * 1024.0);

// How every HRDF of a cluster fits every exemplar of a dictionary: (count, error) per pair,
// the one pass over the cluster that both the start-or-trained choice and the ordering by use
// read.
struct ClusterFits {
  std::size_t k = 0;
  std::vector<std::size_t> count; // [i * k + a]
  std::vector<double> error;      // [i * k + a]
  std::vector<double> slack;      // [i]: what an exemplar may lose on HRDF i and still serve it
  std::vector<std::size_t> best;  // [i]: best_fit
  std::size_t coefficients = 0;   // summed over the best fits: what encoding would give
  double total_error = 0.0;
  // Error beyond each HRDF's epsilon budget, summed: where t capped an HRDF before its error
  // fell within epsilon (all of the error when epsilon = 0).
  double excess_error = 0.0;
  double energy = 0.0; // sum of ||H - mu||^2: what the pairs encode
};

// `dictionary` holds the mean and k pairs. The fits run on threads over the HRDFs (a cluster is
// one task of encode_plane's loop, and an object clustered as one has a single cluster); the
// sums run in HRDF order afterwards, so the result is the same on any number of threads.
ClusterFits fit_cluster(std::span<const float> dictionary, const HrdfSet& cluster, const CodecParams& p) {
  const std::size_t nc = cluster.count();
  const std::span<const float> mean = mean_of(dictionary, cluster.m1, cluster.m2);
  const std::span<const float> pairs = pairs_of(dictionary, cluster.m1, cluster.m2);
  ClusterFits out;
  out.k = p.k;
  out.count.resize(nc * p.k);
  out.error.resize(nc * p.k);
  out.slack.resize(nc);
  out.best.resize(nc);
  std::vector<double> total(nc), budget(nc);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nc), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const HrdfTarget target = target_of(cluster.hrdf(i), mean, p, cluster.m1, cluster.m2);
      const std::vector<ExemplarFit> fits = fit_all(pairs, p.k, target, p, cluster.m1, cluster.m2);
      const std::size_t b = best_fit(fits);
      for (std::size_t a = 0; a < p.k; ++a) {
        out.count[i * p.k + a] = fits[a].count;
        out.error[i * p.k + a] = fits[a].error;
      }
      out.best[i] = b;
      out.slack[i] = std::max(target.budget, fits[b].error + kInterchangeable * target.total);
      total[i] = target.total;
      budget[i] = target.budget;
    }
  });
  for (std::size_t i = 0; i < nc; ++i) {
    const std::size_t b = i * p.k + out.best[i];
    out.coefficients += out.count[b];
    out.total_error += out.error[b];
    out.excess_error += std::max(0.0, out.error[b] - budget[i]);
    out.energy += total[i];
  }
  return out;
}

// Reorders the exemplars of `dictionary` so that the first `useful` of them serve every HRDF of
// the cluster as well as all k do: an HRDF is served by an exemplar that fits it with as few
// coefficients as its best one and an error within its error budget or interchangeable with
// the best (kInterchangeable). Greedy set cover: repeatedly take the exemplar serving the most
// HRDFs not served yet. A cluster of one distinct HRDF (an emitter) needs one exemplar.
TrainedDictionary order_by_use(const std::vector<float>& dictionary, const ClusterFits& fits, int m1, int m2) {
  const std::size_t k = fits.k, nc = fits.best.size();
  const auto serves = [&](std::size_t a, std::size_t i) {
    const std::size_t best = i * k + fits.best[i];
    return fits.count[i * k + a] <= fits.count[best] && fits.error[i * k + a] <= fits.slack[i];
  };
  std::vector<std::size_t> order;
  std::vector<char> taken(k, 0), served(nc, 0);
  std::size_t remaining = nc;
  while (remaining > 0) {
    std::size_t pick = k, most = 0;
    for (std::size_t a = 0; a < k; ++a) {
      if (taken[a]) continue;
      std::size_t gain = 0;
      for (std::size_t i = 0; i < nc; ++i) gain += !served[i] && serves(a, i);
      if (gain > most) {
        most = gain;
        pick = a;
      }
    }
    if (pick == k) break; // cannot happen: every HRDF's best exemplar serves it
    taken[pick] = 1;
    order.push_back(pick);
    for (std::size_t i = 0; i < nc; ++i)
      if (!served[i] && serves(pick, i)) {
        served[i] = 1;
        --remaining;
      }
  }
  TrainedDictionary out;
  out.useful = static_cast<std::uint32_t>(std::max<std::size_t>(order.size(), 1));
  for (std::size_t a = 0; a < k; ++a)
    if (!taken[a]) order.push_back(a);
  const CeobLayout layout{m1, m2};
  const auto pair = static_cast<std::ptrdiff_t>(layout.pair_floats());
  out.values.resize(dictionary.size());
  std::copy_n(dictionary.begin(), layout.mean_floats(), out.values.begin()); // the mean
  for (std::size_t slot = 0; slot < k; ++slot)
    std::copy_n(dictionary.begin() + static_cast<std::ptrdiff_t>(layout.pair_offset(order[slot])), pair,
                out.values.begin() + static_cast<std::ptrdiff_t>(layout.pair_offset(slot)));
  return out;
}

class CeobCodec final : public Codec {
public:
  Method method() const override { return Method::ceob; }

  void check(const CodecParams& p, int m1, int m2) const override {
    // Positions pack as (row << 16) | col, and validate() caps resolutions at 4096.
    if (m1 <= 0 || m2 <= 0 || m1 > 4096 || m2 > 4096)
      throw std::invalid_argument(fmt::format("CEOB: angular resolution {}x{} is out of range [1, 4096]", m1, m2));
    const auto m = static_cast<std::uint32_t>(m1 * m2);
    if (p.k == 0 || p.k > 65535)
      throw std::invalid_argument(fmt::format("CEOB: k = {} exemplar pairs is out of range [1, 65535]", p.k));
    if (p.t == 0 || p.t > m)
      throw std::invalid_argument(fmt::format("CEOB: t = {} coefficients is out of range [1, {}] (m1*m2)", p.t, m));
    if (!(p.epsilon >= 0.0) || !std::isfinite(p.epsilon))
      throw std::invalid_argument(fmt::format("CEOB: epsilon = {} must be a finite value >= 0", p.epsilon));
    if (!(p.peak > 0.0) || !std::isfinite(p.peak))
      throw std::invalid_argument(fmt::format("CEOB: peak = {} must be finite and > 0", p.peak));
    if (!(p.train_fraction > 0.0 && p.train_fraction <= 1.0))
      throw std::invalid_argument(fmt::format("CEOB: training fraction {} is out of range (0, 1]", p.train_fraction));
    if (!(p.membership_tolerance > 0.0 && p.membership_tolerance < 1.0))
      throw std::invalid_argument(
          fmt::format("CEOB: membership tolerance {} is out of range (0, 1)", p.membership_tolerance));
  }

  // k exemplar pairs (default 16, the paper's), t coefficients at most, epsilon as given.
  CodecParams resolve(const CodecRequest& r) const override {
    return {.k = r.k.value_or(kDefaultExemplars), .t = r.t.value_or(r.default_t), .epsilon = r.epsilon};
  }

  std::uint32_t atoms(const CodecParams& p) const override { return p.k; }

  TrainedDictionary train(const HrdfSet& cluster, const CodecParams& p, std::uint64_t seed) const override {
    return train_ceob(cluster, p, seed);
  }

  std::vector<float> keep_atoms(std::span<const float> dictionary, const CodecParams& p, int m1, int m2,
                                std::uint32_t count) const override {
    // The mean, then the pairs, contiguous.
    const std::size_t floats = CeobLayout{m1, m2}.floats(std::min(count, p.k));
    return {dictionary.begin(), dictionary.begin() + static_cast<std::ptrdiff_t>(floats)};
  }

  HrdfCode encode(std::span<const float> dictionary, std::span<const float> hrdf, const CodecParams& p, int m1,
                  int m2) const override {
    const CeobLayout layout{m1, m2};
    const std::size_t m = layout.mean_floats(), pair = layout.pair_floats();
    if (hrdf.size() != m || dictionary.size() != layout.floats(p.k))
      throw std::invalid_argument(fmt::format("CEOB: encode got {} values and a {}-float dictionary, expected {} and {}",
                                              hrdf.size(), dictionary.size(), m, layout.floats(p.k)));
    const HrdfTarget target = target_of(hrdf, mean_of(dictionary, m1, m2), p, m1, m2);
    dictionary = pairs_of(dictionary, m1, m2);
    std::vector<ExemplarFit> fits = fit_all(dictionary, p.k, target, p, m1, m2);
    std::size_t best = best_fit(fits);
    // Parseval is exact only for an exactly orthogonal pair; an fp16-rounded pair is orthogonal
    // to about 1e-3, which biases each estimate by up to that fraction of the HRDF's energy:
    // far more than the differences between good exemplars, and between the near-identical
    // exemplars of a cluster of repeated HRDFs. Decide between the sparsest fits by their real
    // error at storage precision instead (the estimate chose wrongly, by 35 dB, on a cluster of
    // one HRDF; degenerate_cluster_test).
    if (p.storage_fp16) {
      double best_error = std::numeric_limits<double>::infinity();
      for (std::size_t a = 0; a < fits.size(); ++a) {
        if (fits[a].count != fits[best].count) continue;
        fits[a].error = exact_error(dictionary.data() + pair * a, target, fits[a], fits[a].count, p, m1, m2);
        if (fits[a].error < best_error) {
          best_error = fits[a].error;
          best = a;
        }
      }
    }
    const ExemplarFit& chosen = fits[best];
    std::size_t count = chosen.count;
    if (target.budget > 0.0 && count > 0)
      count = verify_budget(dictionary.data() + pair * best, target, chosen, count, p, m1, m2);
    HrdfCode code;
    code.exemplar = static_cast<std::uint16_t>(best);
    code.coefficients.resize(count);
    for (std::size_t j = 0; j < count; ++j)
      code.coefficients[j] = {ceob_index(static_cast<std::uint32_t>(chosen.all.row[j]), static_cast<std::uint32_t>(chosen.all.col[j])),
                              stored_value(chosen.all.value[j], p)};
    return code;
  }

private:
  // Parseval is exact only for an exactly orthogonal pair and unrounded coefficients; the
  // stored pair and values are fp16. Measure the real error of the chosen prefix with the
  // values as they will be stored, and lengthen it (up to t) until epsilon holds, so the
  // threshold is a guarantee at storage precision.
  static std::size_t verify_budget(const float* pair, const HrdfTarget& target, const ExemplarFit& fit, std::size_t count,
                                   const CodecParams& p, int m1, int m2) {
    const Eigen::Map<const RowMatrixF> u(pair, m1, m1);
    const Eigen::Map<const RowMatrixF> v(pair + CeobLayout{m1, m2}.u_floats(), m2, m2);
    Matrix residual = target.h.cast<double>();
    const auto subtract = [&](std::size_t j) {
      residual.noalias() -= static_cast<double>(stored_value(fit.all.value[j], p)) * u.col(fit.all.row[j]).cast<double>() *
                            v.col(fit.all.col[j]).cast<double>().transpose();
    };
    for (std::size_t j = 0; j < count; ++j) subtract(j);
    while (residual.squaredNorm() > target.budget && count < fit.all.value.size() && fit.all.value[count] != 0.0)
      subtract(count++);
    return count;
  }

};

} // namespace

std::size_t ceob_training_size(std::size_t nc, const CodecParams& params) {
  const auto fraction = static_cast<std::size_t>(std::ceil(params.train_fraction * static_cast<double>(nc)));
  return std::clamp<std::size_t>(std::max<std::size_t>(fraction, std::min<std::size_t>(nc, params.k)), 1, nc);
}

namespace {

using detail::AnnealedPairs; // ceob_anneal_file.h

// How a dictionary encodes a cluster as it will be stored (stored_error).
struct StoredFit {
  double error = 0.0; // squared error, summed over the HRDFs
  // What one more coefficient is worth here: the energy of the last of the t coefficients,
  // averaged over the HRDFs (zero for an HRDF that t does not cap).
  double marginal = 0.0;
};

// Encodes every HRDF of `cluster` with `dictionary` (a mean and k pairs) nearly as encode()
// does: the dictionary and the coefficients at storage precision, t coefficients (epsilon 0),
// the real error of the reconstruction. The pair is the one the Parseval estimate prefers
// (encode() decides between equally sparse pairs by their real errors; one reconstruction per
// HRDF instead of k suffices to compare two dictionaries). On threads over the HRDFs, summed
// in HRDF order.
StoredFit stored_error(const std::vector<float>& dictionary, const HrdfSet& cluster, const CodecParams& p) {
  const int m1 = cluster.m1, m2 = cluster.m2;
  std::vector<float> d = dictionary;
  if (p.storage_fp16)
    for (float& v : d) v = stored_value(v, p);
  CodecParams exact = p;
  exact.epsilon = 0.0;
  const std::span<const float> mean = mean_of(d, m1, m2), pairs = pairs_of(d, m1, m2);
  const std::size_t nc = cluster.count();
  const double m = static_cast<double>(m1) * m2;
  std::vector<double> error(nc), last(nc);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nc), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const HrdfTarget target = target_of(cluster.hrdf(i), mean, exact, m1, m2);
      const std::vector<ExemplarFit> fits = fit_all(pairs, p.k, target, exact, m1, m2);
      const std::size_t b = best_fit(fits);
      const ExemplarFit& best = fits[b];
      error[i] = exact_error(pairs.data() + pair_size(m1, m2) * b, target, best, best.count, exact, m1, m2);
      const double v = best.count == p.t ? best.all.value[best.count - 1] : 0.0;
      last[i] = m * v * v; // Parseval, at the storage scale (codec.h)
    }
  });
  return {std::accumulate(error.begin(), error.end(), 0.0), std::accumulate(last.begin(), last.end(), 0.0) / static_cast<double>(nc)};
}

// Whether a cluster mean is worth its bytes: the error it takes away must exceed what the same
// bytes spent on coefficients would take away, at the plain encoding's marginal rate (the
// energy of its last coefficient per HRDF). A mean is m fp16 values; a coefficient an fp16
// value and its position. And the mean must not outweigh the cluster's own coefficients: in a
// cluster of a few HRDFs, each exact to fp16 with fewer than t coefficients, the marginal rate is
// zero and the rate model says nothing, while the plane's other clusters would put the bytes to
// better use. Comparing errors alone kept means on clusters of one to four HRDFs of the
// synthetic Figure 4 sphere (quality_table.csv), where a mean makes a tiny error tinier: 0.00
// to 0.24 dB for 4.5 % more bytes. The rule charges one mean to the cluster that keeps it; the
// format stores a mean for every cluster of a plane once one keeps one (zeros for the others:
// format.md, "cluster means"), which this choice, made cluster by cluster, does not see.
bool mean_pays(const StoredFit& plain, const StoredFit& centred, std::size_t n, std::uint32_t t, int m1, int m2) {
  const double mean_bytes = 2.0 * m1 * m2;
  const double coefficient_bytes = 2.0 + static_cast<double>(format::bits_for(static_cast<std::uint64_t>(m1)) +
                                                             format::bits_for(static_cast<std::uint64_t>(m2))) / 8.0;
  const double gain = plain.error - centred.error;
  return gain > plain.marginal * (mean_bytes / coefficient_bytes) &&
         mean_bytes <= static_cast<double>(n) * t * coefficient_bytes;
}

// The HRDFs training reads, taken less `mu`, and the exemplar pairs it starts from.
struct TrainingStart {
  std::vector<Matrix> h;
  std::vector<MatrixF> hf;
  std::vector<Exemplar> ex;
  std::vector<float> packed; // pack_dictionary(mu, ex)
};

// Exemplar a starts as the singular bases of training HRDF a (the K-Means++ picks are far
// apart, so the starting pairs are diverse): its own projection is then diagonal, and HRDFs like
// it are sparse from the first S update. Random orthogonal starts (the paper's) leave
// near-low-rank data, such as an emitter's constant HRDFs, at a fixed point where S stays
// dense: 27 dB against 42.5 dB for the content scene's ceiling light, and a LOD level 1 of its
// diffuse room at 31.6 dB against 57.2 dB (docs/codecs.md). A cluster with fewer HRDFs than
// exemplars fills the rest with random orthogonal pairs.
TrainingStart start_from(const HrdfSet& cluster, const std::vector<std::size_t>& picked, std::span<const float> mu,
                         const CodecParams& p, std::uint64_t seed) {
  const int m1 = cluster.m1, m2 = cluster.m2;
  TrainingStart s;
  const Eigen::Map<const RowMatrixF> mm(mu.data(), m1, m2);
  for (std::size_t i : picked) {
    const Eigen::Map<const RowMatrixF> hi(cluster.hrdf(i).data(), m1, m2);
    s.hf.push_back(hi - mm);
    s.h.push_back(s.hf.back().cast<double>());
  }
  Rng rng(derive_seed(seed, 2));
  s.ex.resize(p.k);
  for (std::size_t a = 0; a < s.ex.size(); ++a) {
    Exemplar& e = s.ex[a];
    if (a < picked.size()) {
      std::tie(e.u, e.v) = singular_bases(s.h[a]);
    } else {
      e.u = random_orthogonal(m1, rng);
      e.v = random_orthogonal(m2, rng);
    }
    e.refresh();
  }
  s.packed = pack_dictionary(mu, s.ex);
  return s;
}

// Deterministic annealing (Eq. 1-2) from `start`, then the refinement on the whole `cluster`: the
// trained pairs, packed with `mu`, or empty where there is nothing to train (the training HRDFs
// all black: any basis is exact).
std::vector<float> train_pairs(TrainingStart& start, const HrdfSet& cluster, std::span<const float> mu,
                               const CodecParams& p, bool record, CeobTrace& out) {
  out.levels = out.sweeps = 0;
  out.converged = false;
  out.binariness = 0.0;
  out.refine_sweeps = 0;
  out.refine_before = out.refine_after = 0.0;
  out.refine_converged = false;
  out.free_energy.clear();
  out.level.clear();
  const std::size_t count = start.h.size();
  Trainer tr{start.h, start.hf, p.t, start.ex, {}, {}, {}, {}, 0.0};
  tr.s.assign(count, std::vector<SparseS>(p.k));
  tr.energy = Matrix::Zero(static_cast<Eigen::Index>(count), p.k);
  tr.membership = Matrix::Constant(static_cast<Eigen::Index>(count), p.k, 1.0 / p.k);
  tr.norm2.resize(count);
  double mean_energy = 0.0;
  for (std::size_t i = 0; i < count; ++i) mean_energy += tr.norm2[i] = start.h[i].squaredNorm();
  mean_energy /= static_cast<double>(count);
  if (!(mean_energy > 0.0)) return {};

  const auto note = [&](int level) {
    if (!record) return;
    out.free_energy.push_back(tr.free_energy_exact());
    out.level.push_back(level);
  };
  tr.beta = kBetaStart / mean_energy;
  tr.update_s();
  for (int level = 0; level < kMaxLevels; ++level) {
    out.levels = level + 1;
    note(level);
    ++out.sweeps;
    tr.update_u();
    note(level);
    tr.update_v();
    note(level);
    tr.update_s();
    note(level);
    tr.update_m();
    note(level);
    if (tr.binariness() < p.membership_tolerance) {
      out.converged = true;
      break;
    }
    tr.beta *= kBetaGrowth;
  }
  out.binariness = tr.binariness();
  refine(tr.ex, cluster, mu, p.t, out);
  return pack_dictionary(mu, tr.ex);
}

AnnealedPairs anneal(const HrdfSet& cluster, const CodecParams& p, std::uint64_t seed, bool record) {
  const std::size_t nc = cluster.count();
  AnnealedPairs result;
  CeobTrace& out = result.trace;

  // The training subset: K-Means++ seeding inside the cluster picks HRDFs that are far apart
  // radiometrically, so rare highlights are represented (Section 4). Its L1 distances do not
  // change when a mean is subtracted, so both variants below train on the same picks.
  const std::size_t count = ceob_training_size(nc, p);
  // Seeding picks one at a time, so the first k picks are the same however many follow: a
  // preview (no annealing) needs only those, for the starting pairs.
  const std::size_t picks = p.anneal ? count : std::min<std::size_t>(count, p.k);
  const std::vector<std::size_t> picked = kmeanspp_seed(cluster, picks, derive_seed(seed, 1));
  out.training_size = count;

  // The cluster mean (in HRDF order, in double: the same bits on any thread count).
  const std::size_t m = cluster.hrdf_size();
  std::vector<double> sum(m, 0.0);
  for (std::size_t i = 0; i < nc; ++i) {
    const std::span<const float> hi = cluster.hrdf(i);
    for (std::size_t j = 0; j < m; ++j) sum[j] += hi[j];
  }
  std::vector<float> mean(m);
  for (std::size_t j = 0; j < m; ++j) mean[j] = static_cast<float>(sum[j] / static_cast<double>(nc));
  const std::vector<float> no_mean(m, 0.0f);
  const bool may_use_mean = p.cluster_means && mean != no_mean;

  // The paper's codec first: pairs for the HRDFs as they are.
  TrainingStart plain = start_from(cluster, picked, no_mean, p, seed);
  result.start = plain.packed;
  if (p.anneal) result.trained = train_pairs(plain, cluster, no_mean, p, record, out);
  // The preview (no annealing) is the plain start: the comparison below encodes the cluster two
  // or three times, which made the editor's preview 0.35 s slower on the Figure 4 scene (2.1 s
  // after a change of tau, against 1.7 s).
  if (!may_use_mean || !p.anneal) {
    result.black = p.anneal && result.trained.empty();
    return result;
  }

  // Cluster means (not in the paper): CPCA's stored mean makes near-constant HRDFs (emitters,
  // diffuse walls) almost free, while an exemplar pair spends coefficients on the part every
  // HRDF of the cluster shares and, at fp16, reconstructs even a constant HRDF only to the
  // rounding of its factors (the content scene's ceiling light: 44.8 dB against CPCA's 56.2).
  // The HRDFs are encoded less their mean only where that measures better than the paper's
  // codec: when the starting pairs for the HRDFs less the mean encode the whole cluster, as it
  // will be stored, with less error than the better of the plain start and the plain trained
  // pairs, training runs again on the HRDFs less the mean, and its result replaces the plain
  // one. Training from a start that looked better first (without this comparison against the
  // trained plain pairs) lost 1.8 dB on the Figure 4 sphere at t = 16, where plain training
  // gains more than the mean does. The comparison is at t coefficients (epsilon 0), so that it
  // does not depend on epsilon and one annealing serves every epsilon; the mean must take
  // more error away than its bytes would as coefficients (mean_pays).
  StoredFit plain_fit = stored_error(result.start, cluster, p);
  if (!result.trained.empty())
    if (const StoredFit trained = stored_error(result.trained, cluster, p); trained.error < plain_fit.error) plain_fit = trained;
  TrainingStart centred = start_from(cluster, picked, mean, p, seed);
  if (!mean_pays(plain_fit, stored_error(centred.packed, cluster, p), nc, p.t, cluster.m1, cluster.m2)) {
    result.black = p.anneal && result.trained.empty();
    return result;
  }
  result.mean_kept = out.mean_kept = true;
  result.start = centred.packed;
  result.trained = train_pairs(centred, cluster, mean, p, record, out);
  result.black = result.trained.empty(); // all equal to the mean: nothing left to encode
  return result;
}

// The epsilon-dependent end of training: the better of the start and the trained pairs on the
// whole cluster, ordered by use.
TrainedDictionary finish_training(const AnnealedPairs& pairs, const HrdfSet& cluster, const CodecParams& p,
                                  CeobTrace& out) {
  const int m1 = cluster.m1, m2 = cluster.m2;
  out.mean_kept = pairs.mean_kept;
  if (pairs.black || pairs.trained.empty()) { // nothing to encode, or a preview (CodecParams::anneal)
    out.kept_start = !pairs.black;
    return order_by_use(pairs.start, fit_cluster(pairs.start, cluster, p), m1, m2);
  }
  // Deterministic annealing starts hot, where every exemplar is pulled towards every HRDF, and
  // may settle in a worse minimum of Eq. 1 than the singular-basis start it began from (on a
  // cluster of two distinct 16 x 8 HRDFs and k = 2 the start is exact to fp16, while the
  // trained pairs left 2.4e-4 of the energy). Keep whichever encodes the whole cluster
  // better, so that training never loses to its own start.
  //
  // With a threshold, the error epsilon allows is the user's to spend and fewer coefficients is
  // the goal, but only among dictionaries that leave the same error beyond it: HRDFs that t caps
  // before they reach epsilon keep an excess, and a dictionary that saves a few coefficients by
  // a larger excess is worse at every epsilon. Comparing coefficients first chose the start on
  // the Figure 4 ground at any epsilon > 0 and lost 8 dB against epsilon = 0 for 0.1% of the
  // bytes; the excess is also what makes epsilon -> 0 choose as epsilon = 0 does.
  ClusterFits trained_fits = fit_cluster(pairs.trained, cluster, p);
  ClusterFits start_fits = fit_cluster(pairs.start, cluster, p);
  bool start_wins = start_fits.total_error < trained_fits.total_error;
  if (p.epsilon > 0.0) {
    const double same = kInterchangeable * trained_fits.energy; // fp16's own error, about
    if (std::abs(start_fits.excess_error - trained_fits.excess_error) > same)
      start_wins = start_fits.excess_error < trained_fits.excess_error;
    else
      start_wins = std::pair(start_fits.coefficients, start_fits.total_error) <
                   std::pair(trained_fits.coefficients, trained_fits.total_error);
  }
  out.kept_start = start_wins;
  return start_wins ? order_by_use(pairs.start, start_fits, m1, m2) : order_by_use(pairs.trained, trained_fits, m1, m2);
}

// Annealing is most of CEOB's encoding time and does not depend on epsilon, so the pairs of
// recent clusters are kept in memory: a re-encode that changes only epsilon (the editor's error
// slider, every trial of the target mode's search, a cook listing several objects with the
// same cluster) finishes from them instead of annealing again. The key is everything anneal()
// reads (the cluster's values, m1, m2, k, t, the training fraction, the membership tolerance,
// the preview and cluster-means switches, the storage precision the means' choice measures at,
// the seed) and kAnnealVersion, hashed with XXH3-128; a hit returns exactly what annealing
// would, so results do not depend on what was cached. Least recently used entries go first past
// kMemoBytes. Where the params name a folder (CodecParams::ceob_memo), entries are also kept on
// disk (ceob_anneal_file.h), for later processes.
class AnnealMemo {
public:
  static constexpr std::size_t kMemoBytes = std::size_t{256} << 20;
  // Bump when annealing (or anything it calls) changes what it computes: entries on disk
  // outlive the build that wrote them.
  static constexpr std::uint32_t kAnnealVersion = 3; // 2: one sweep per level, then the refinement; 3: polar factors by eigendecomposition

  struct Key {
    XXH128_hash_t hash;
    bool operator==(const Key& o) const { return XXH128_isEqual(hash, o.hash) != 0; }
  };

  static Key key_of(const HrdfSet& cluster, const CodecParams& p, std::uint64_t seed) {
    XXH3_state_t* state = XXH3_createState();
    if (!state) throw std::bad_alloc();
    XXH3_128bits_reset(state);
    const auto feed = [&](const auto& v) { XXH3_128bits_update(state, &v, sizeof(v)); };
    feed(kAnnealVersion);
    feed(std::int32_t{cluster.m1});
    feed(std::int32_t{cluster.m2});
    feed(std::uint64_t{cluster.count()});
    feed(p.k);
    feed(p.t);
    feed(p.train_fraction);
    feed(p.membership_tolerance);
    feed(p.anneal); // train_ceob never stores a preview; keyed anyway, so it never could match one
    feed(p.cluster_means);
    feed(p.storage_fp16); // the means' choice measures at storage precision
    feed(seed);
    XXH3_128bits_update(state, cluster.values.data(), cluster.values.size_bytes());
    const Key key{XXH3_128bits_digest(state)};
    XXH3_freeState(state);
    return key;
  }

  std::shared_ptr<const AnnealedPairs> find(const Key& key) {
    const std::lock_guard lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->first == key) {
        entries_.splice(entries_.begin(), entries_, it); // most recent first
        return entries_.front().second;
      }
    return nullptr;
  }

  void store(const Key& key, std::shared_ptr<const AnnealedPairs> pairs) {
    const std::lock_guard lock(mutex_);
    for (const auto& e : entries_)
      if (e.first == key) return; // another thread annealed the same cluster meanwhile
    bytes_ += pairs->bytes();
    entries_.emplace_front(key, std::move(pairs));
    while (bytes_ > kMemoBytes && entries_.size() > 1) {
      bytes_ -= entries_.back().second->bytes();
      entries_.pop_back();
    }
  }

  static AnnealMemo& instance() {
    static AnnealMemo memo;
    return memo;
  }

  void clear() {
    const std::lock_guard lock(mutex_);
    entries_.clear();
    bytes_ = 0;
  }

private:
  std::mutex mutex_;
  std::list<std::pair<Key, std::shared_ptr<const AnnealedPairs>>> entries_; // most recent first
  std::size_t bytes_ = 0;
};

} // namespace

TrainedDictionary train_ceob(const HrdfSet& cluster, const CodecParams& p, std::uint64_t seed, CeobTrace* trace,
                             bool record, bool memo) {
  if (cluster.count() == 0) throw std::invalid_argument("CEOB: cannot train on an empty cluster");
  CeobTrace local;
  CeobTrace& out = trace ? *trace : local;
  if (record || !memo || !p.anneal) { // the tests' record and the preview (cheap): afresh
    const AnnealedPairs pairs = anneal(cluster, p, seed, record);
    out = pairs.trace;
    return finish_training(pairs, cluster, p, out);
  }
  AnnealMemo& cache = AnnealMemo::instance();
  const AnnealMemo::Key key = AnnealMemo::key_of(cluster, p, seed);
  CeobMemoUse* use = p.ceob_memo.get();
  const auto count = [&](std::atomic<std::size_t> CeobMemoUse::*counter) {
    if (use) ++(use->*counter);
  };
  const std::filesystem::path dir = use ? use->directory : std::filesystem::path();
  std::shared_ptr<const AnnealedPairs> pairs = cache.find(key);
  if (pairs) {
    count(&CeobMemoUse::memory_hits);
  } else if (!dir.empty()) {
    if (std::optional<AnnealedPairs> loaded = detail::load_annealed(dir, key.hash, CeobLayout{cluster.m1, cluster.m2}.floats(p.k))) {
      pairs = std::make_shared<const AnnealedPairs>(std::move(*loaded));
      count(&CeobMemoUse::disk_hits);
      cache.store(key, pairs);
    }
  }
  if (!pairs) {
    pairs = std::make_shared<const AnnealedPairs>(anneal(cluster, p, seed, false));
    count(&CeobMemoUse::anneals);
    cache.store(key, pairs);
    if (!dir.empty()) {
      // A cache that cannot be written costs the next process time, not this encoding: counted
      // and reported (the cook warns), not thrown through the encoder.
      try {
        detail::store_annealed(dir, key.hash, *pairs);
        count(&CeobMemoUse::disk_writes);
      } catch (const std::exception& e) {
        use->note_write_failure(e.what());
      }
    }
  }
  out = pairs->trace;
  return finish_training(*pairs, cluster, p, out);
}

void CeobMemoUse::note_write_failure(const std::string& what) {
  ++disk_write_failures;
  const std::lock_guard lock(mutex_);
  if (first_write_failure_.empty()) first_write_failure_ = what;
}

std::string CeobMemoUse::first_write_failure() const {
  const std::lock_guard lock(mutex_);
  return first_write_failure_;
}

void clear_ceob_memo() { AnnealMemo::instance().clear(); }

const Codec& ceob_codec() {
  static const CeobCodec codec;
  return codec;
}

} // namespace slf::cook
