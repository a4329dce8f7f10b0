// SPDX-License-Identifier: Apache-2.0
// K-SVD: a learned dictionary per cluster with sparse codes, the paper's fourth comparison
// method. based on: Bryt & Elad 2008 (K-SVD for compression); Aharon, Elad &
// Bruckstein 2006, "K-SVD: An Algorithm for Designing Overcomplete Dictionaries for Sparse
// Representation" (Section IV, Fig. 2); Rubinstein, Zibulevsky & Elad 2008, "Efficient
// Implementation of the K-SVD Algorithm using Batch Orthogonal Matching Pursuit" (Batch-OMP,
// Algorithm 3, and the rank-1 update by alternating least squares, Section 4); Pati et al.
// 1993 (OMP).
//
// Each HRDF y (m = m1*m2 values) is approximated as D x with D an m x K dictionary of
// unit-norm atoms and x at most t non-zeros. Training alternates, until an iteration (the tenth
// or later) lowers the error by less than 1e-3 of it (at most ksvd_iterations rounds):
//   1. sparse coding: OMP gives each training HRDF a t-sparse code in the current D;
//   2. atom swap (a monotone form of Aharon et al.'s atom replacement): the atom carrying the
//      least coefficient energy is tentatively replaced by the principal direction of the
//      residuals and the codes are redone; kept only if the total error drops. It lets
//      training leave the local minimum where one atom straddles two true directions;
//   3. atoms no code uses are re-seeded from the worst-represented HRDF's residual;
//   4. dictionary update: for each atom k in turn, the residual restricted to the HRDFs
//      whose code uses k, E_k = R_k + d_k x_k^T, is replaced by its best rank-1
//      approximation d_k' x_k'^T, updating the atom and its coefficients together.
// Step 4 never increases ||Y - DX||_F^2 for fixed supports, steps 2 and 3 by construction
// neither; step 1 alone could (OMP is greedy), so each HRDF keeps the best of its new OMP
// code, the least-squares refit on its previous support, and its previous code: the total
// error is non-increasing over the iterations (the proof is in ksvd.cpp; it holds in floating
// point, not just in exact arithmetic). Encoding is OMP against the trained dictionary,
// coefficients in descending magnitude so a prefix is the LOD truncation (encoded_plane.h).
//
// Threading: every function here is pure (no shared state) and safe to call concurrently.
// Determinism: the same inputs and seed give bit-identical results.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "slf/cook/encode/codec.h"

namespace slf::cook {

// The K-SVD codec. atoms(params) = params.k; check() accepts 1 <= k <= 65535 and
// 1 <= t <= min(k, m1*m2). The returned object lives for the whole program.
const Codec& ksvd_codec();

inline constexpr std::uint32_t kDefaultAtoms = 64; // k, the paper's (at least: 2 t where that is more)

// What train_ksvd did, for tests and tuning.
struct KsvdTrace {
  // ||Y - DX||_F^2 over the cluster (in double) after each iteration: at most ksvd_iterations
  // entries, non-increasing. It is the sum of the training residuals the algorithm keeps up
  // to date, which equals the freshly recomputed error up to rounding (~1e-12 relative).
  std::vector<double> error_per_iteration;
  // Atoms that no training HRDF used and that were re-seeded, summed over the iterations.
  std::uint32_t replaced_atoms = 0;
  // Atom swaps that were kept (at most one per iteration).
  std::uint32_t swapped_atoms = 0;
  // Training stopped because an iteration (the tenth or later) lowered the error by less than
  // 1e-3 of it, or the error reached zero (else it ran ksvd_iterations).
  bool converged = false;
  // What plain OMP (the encoding) gives the cluster with each iteration's dictionary (entry j is
  // iteration j + 1's), and the iteration whose dictionary is returned: the one OMP encodes best
  // (0: the initial dictionary, whose error has no entry here).
  std::vector<double> encoding_error_per_iteration;
  std::uint32_t best_iteration = 0;
};

// Trains one cluster's dictionary: m x params.k floats, row-major D(alpha, atom), atoms of
// norm sqrt(m) (unit atoms at the storage scale of codec.h; m = cluster.hrdf_size()), ordered
// by use: the atoms the cluster's final codes use, most used first (TrainedDictionary::useful
// of them), then the unused ones. params.t atoms per training HRDF, at most
// params.ksvd_iterations iterations (fewer once they converge: KsvdTrace::converged); the
// dictionary returned is the iteration's that plain OMP encodes the cluster best with
// (KsvdTrace::best_iteration).
// Initialisation: params.k distinct training HRDFs chosen with Rng(seed), normalised (the
// usual choice, Aharon et al. 2006 Section V). A cluster with fewer HRDFs than atoms, or
// all-zero HRDFs, fills the remaining atoms with normalised Gaussian vectors from the same Rng.
// Each iteration tries one atom swap (above). Atoms that are still unused after it are
// re-seeded with the normalised residual of the worst-represented training HRDF (each HRDF
// used at most once per iteration), or a normalised Gaussian vector once the residuals are
// all zero; this never changes the error.
// Preconditions: codec check() passed for (params, m1, m2) and cluster.count() >= 1; throws
// std::invalid_argument otherwise. `trace`, when not null, is overwritten.
TrainedDictionary train_ksvd(const HrdfSet& cluster, const CodecParams& params, std::uint64_t seed,
                             KsvdTrace* trace = nullptr);

// Orthogonal matching pursuit of `hrdf` (m values) in `dictionary` (m x atoms, row-major,
// atoms of one common norm): at most t atoms, each step taking the atom most correlated with the
// residual and refitting all chosen coefficients by least squares (Cholesky, updated per step
// as in Batch-OMP). Stops early when the residual energy drops below 1e-12 of ||hrdf||^2,
// when no atom correlates with the residual, or when every remaining atom lies in the span of
// the chosen ones. Returns the non-zero coefficients (index = atom id) sorted by descending
// |value|, ties by atom id; exemplar = 0. Throws std::invalid_argument if
// dictionary.size() != hrdf.size() * atoms.
HrdfCode omp_encode(std::span<const float> dictionary, std::uint32_t atoms, std::span<const float> hrdf,
                    std::uint32_t t);

} // namespace slf::cook
