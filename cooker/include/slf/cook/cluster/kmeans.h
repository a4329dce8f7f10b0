// SPDX-License-Identifier: Apache-2.0
// Spatial clustering of HRDFs (the paper, Section 2): K-Means with K-Means++ seeding
// (Arthur & Vassilvitskii 2007) under the L1 norm ||H_i - H_j||_1, whose centroid update is
// the element-wise median (k-medians), robust against outlier HRDFs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "slf/cook/encode/codec.h"

namespace slf::cook {

struct KMeansParams {
  std::size_t clusters = 8; // tau
  std::uint64_t seed = 1;
  int max_iterations = 50;
  int threads = 0; // 0: all cores. Results do not depend on it.
};

struct Clustering {
  std::vector<std::uint32_t> cluster_of; // chi: n entries in [0, tau)
  std::vector<float> centroids;          // tau x m1*m2 medians
  double cost = 0.0;                     // sum of L1 distances to the assigned centroid
  int iterations = 0;
};

// ||a - b||_1 of two HRDFs (equal sizes), summed in double in a fixed order: the distance
// clustering and K-Means++ seeding use.
double l1_distance(std::span<const float> a, std::span<const float> b);

// K-Means++ seeding: `count` distinct indices into `data`, the first uniformly at random,
// each next with probability proportional to its L1 distance to the nearest chosen one (the
// paper's Section 2, also used to pick CEOB's training subsets). Deterministic in `seed`.
// Throws std::invalid_argument if count > data.count() or count == 0.
std::vector<std::size_t> kmeanspp_seed(const HrdfSet& data, std::size_t count, std::uint64_t seed);

// Clusters `data` into params.clusters groups. Empty clusters are re-seeded with the HRDF
// farthest from its centroid, so every cluster ends non-empty. Throws std::invalid_argument
// with a clear message if tau == 0 or tau > n.
Clustering kmeans_l1(const HrdfSet& data, const KMeansParams& params);

} // namespace slf::cook
