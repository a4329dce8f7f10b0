// SPDX-License-Identifier: Apache-2.0
// Clustered Exemplar Orthogonal Bases (the paper, Section 4; based on Gurumoorthy et al.
// 2010, "A Method for Compact Image Representation Using Sparse Matrix and Tensor
// Projections onto Exemplar Orthonormal Bases").
//
// Training (Eq. 1-2) learns k pairs of orthogonal bases (U_a: m1 x m1, V_a: m2 x m2) per
// cluster such that every training HRDF has a t-sparse projection S = U_a^T H V_a onto one
// pair. Deterministic annealing: memberships M start at 1/k and sharpen as the temperature
// parameter beta grows; at each beta the updates of S, U, V and M run sequentially until
// the free energy settles. Each update minimises the free energy
//   F = sum_ia M_ia E_ia + (1/beta) sum_ia M_ia log M_ia,  E_ia = ||H_i - U_a S_ia V_a^T||^2
// over its own block (S: Parseval + hard threshold; U, V: orthogonal Procrustes, the polar
// factor of Y (or Z) from its SVD; M: the softmax of Eq. 2), so F never increases at a
// fixed beta. Annealing stops when M is near binary (Section 4).
//
// Not in the paper: annealing runs on a subset of the cluster (the training fraction), and its
// pairs then fit the rest of the cluster worse than the subset; a refinement on the whole
// cluster follows, the beta -> infinity limit of the same updates (every HRDF wholly in its
// best pair), until a sweep gains less than a tolerance (ceob.cpp, refine; docs/codecs.md).
//
// Testing (encode) projects an HRDF onto every exemplar pair of its cluster, nullifies the
// smallest coefficients greedily while the error stays within epsilon (docs/codecs.md), and
// keeps the pair that gives the sparsest result with the least error. Orthogonality makes
// the error of dropping coefficients the sum of their squares, so no reconstruction is needed
// to find the prefix; between the sparsest pairs, the real error at fp16 storage precision
// decides (a rounded pair is only orthogonal to about 1e-3).
//
// Training ends by keeping the better of the trained pairs and their singular-basis start on
// the whole cluster, and orders the pairs by use (Codec::train): a cluster of one distinct
// HRDF needs one pair, and encode_plane stores no more than the plane's clusters need.
//
// Not in the paper: a cluster whose HRDFs share much (an emitter, a diffuse wall) is encoded
// less its mean, where that measures better from the starting pairs (ceob.cpp, "Cluster
// means"; docs/codecs.md). The mean is stored with the pairs and decoded as H = mu + U S V^T.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "slf/cook/encode/codec.h"

namespace slf::cook {

const Codec& ceob_codec();

inline constexpr std::uint32_t kDefaultExemplars = 16; // k, the paper's

// What training did, for tests and reports.
struct CeobTrace {
  // Free energy after every update step (only filled when recording is requested: it costs
  // one extra projection per step), with the beta level it was measured at.
  std::vector<double> free_energy;
  std::vector<int> level;
  int levels = 0;          // beta values visited
  int sweeps = 0;          // sequential update sweeps in total
  double binariness = 0.0; // ||M - round(M)||^2 / n_train at the end
  bool converged = false;  // binariness fell below membership_tolerance within the level cap
  std::size_t training_size = 0;
  // The refinement on the whole cluster after annealing (ceob.cpp, refine): its sweeps, the
  // summed squared error of the HRDFs' best t-sparse fits before and after (Parseval, in the
  // units of the HRDFs squared), and whether it stopped because a sweep gained less than
  // its tolerance (else it reached its sweep cap).
  int refine_sweeps = 0;
  double refine_before = 0.0, refine_after = 0.0;
  bool refine_converged = false;
  bool kept_start = false; // the singular-basis start encoded the cluster better than training
  bool mean_kept = false;  // the pairs encode the HRDFs less the cluster mean (CodecParams::cluster_means)
};

// Trains one cluster's exemplars: the dictionary in the EncodedPlane CEOB layout (the cluster
// mean or zeros, then k pairs, each sqrt(m1) U then sqrt(m2) V, row-major), ordered by use (Codec::train). `record` fills
// trace->free_energy (slower). Deterministic in seed. The annealed pairs of recent clusters are
// kept in memory and reused where only epsilon differs (ceob.cpp, AnnealMemo); `memo` = false
// anneals afresh and keeps nothing (benchmarks; the tests that compare the two). A hit returns
// exactly what annealing afresh would; so does an entry on disk (CeobMemoUse). With params.anneal = false nothing is annealed: the
// dictionary is the singular-basis start that training begins from (a preview, in a small
// fraction of the time; trace->kept_start is set and levels = sweeps = 0).
TrainedDictionary train_ceob(const HrdfSet& cluster, const CodecParams& params, std::uint64_t seed,
                             CeobTrace* trace = nullptr, bool record = false, bool memo = true);

// Where the annealed pairs also persist, for later processes, and how train_ceob found them, for
// the encodings that share it (CodecParams::ceob_memo: cook_scene makes one per cook, with its
// cache folder). Entries on disk are DIR/<key>.anneal (ceob_anneal_file.h), written atomically and
// validated on read (a bad entry is a miss). Any thread.
struct CeobMemoUse {
  explicit CeobMemoUse(std::filesystem::path dir = {}) : directory(std::move(dir)) {}
  const std::filesystem::path directory; // empty: memory only
  std::atomic<std::size_t> memory_hits{0}, disk_hits{0}, anneals{0}, disk_writes{0}, disk_write_failures{0};
  void note_write_failure(const std::string& what);
  std::string first_write_failure() const; // what the first failed write said

private:
  mutable std::mutex mutex_;
  std::string first_write_failure_;
};

// Forgets the annealed pairs kept in memory (tests: a later train_ceob reads the disk or anneals).
void clear_ceob_memo();

// Number of HRDFs of a cluster of nc that CEOB trains on: ceil(train_fraction * nc), but at
// least min(nc, k) so that every exemplar can attract data.
std::size_t ceob_training_size(std::size_t nc, const CodecParams& params);

} // namespace slf::cook
