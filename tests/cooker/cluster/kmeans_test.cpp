// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/cluster/kmeans.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "cooker/test_data.h"

namespace slf::cook {
namespace {

using testing::as_set;
using testing::lobe_plane;

// Well-separated groups: constant HRDFs at levels 0, 10, 20 plus small noise.
HrdfPlane separated(std::size_t per_group, int groups, std::uint64_t seed) {
  HrdfPlane p(per_group * groups, 4, 4);
  Rng rng(seed);
  for (std::size_t i = 0; i < p.n; ++i)
    for (float& v : p.hrdf(i)) v = static_cast<float>(10.0 * static_cast<double>(i % groups) + 0.1 * rng.normal());
  return p;
}

// The plain algorithm kmeans_l1 implements (every distance measured in every iteration, every
// median recomputed): the oracle for its bounds, which may only skip work whose outcome is certain.
Clustering plain_kmedians(const HrdfSet& data, std::size_t tau, std::uint64_t seed, int max_iterations) {
  const std::size_t n = data.count(), m = data.hrdf_size();
  const auto l1 = [&](std::size_t i, const float* c) { return l1_distance(data.hrdf(i), {c, m}); };
  Clustering out;
  out.centroids.resize(tau * m);
  const std::vector<std::size_t> seeds = kmeanspp_seed(data, tau, seed);
  for (std::size_t c = 0; c < tau; ++c) std::copy_n(data.hrdf(seeds[c]).begin(), m, out.centroids.begin() + c * m);
  out.cluster_of.assign(n, 0);
  std::vector<double> distance(n);
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      std::uint32_t best_c = 0;
      for (std::size_t c = 0; c < tau; ++c) {
        const double d = l1(i, out.centroids.data() + c * m);
        if (d < best) {
          best = d;
          best_c = static_cast<std::uint32_t>(c);
        }
      }
      changed |= best_c != out.cluster_of[i];
      out.cluster_of[i] = best_c;
      distance[i] = best;
    }
    out.iterations = iteration + 1;
    std::vector<std::size_t> members(tau, 0);
    for (std::uint32_t c : out.cluster_of) ++members[c];
    for (std::size_t c = 0; c < tau; ++c) {
      if (members[c] != 0) continue;
      std::size_t far = n;
      for (std::size_t i = 0; i < n; ++i)
        if (members[out.cluster_of[i]] > 1 && (far == n || distance[i] > distance[far])) far = i;
      --members[out.cluster_of[far]];
      out.cluster_of[far] = static_cast<std::uint32_t>(c);
      distance[far] = 0.0;
      ++members[c];
      changed = true;
    }
    if (!changed && iteration > 0) break;
    for (std::size_t c = 0; c < tau; ++c) {
      std::vector<float> column;
      for (std::size_t j = 0; j < m; ++j) {
        column.clear();
        for (std::size_t i = 0; i < n; ++i)
          if (out.cluster_of[i] == c) column.push_back(data.hrdf(i)[j]);
        std::sort(column.begin(), column.end());
        const std::size_t mid = column.size() / 2;
        out.centroids[c * m + j] = column.size() % 2 ? column[mid] : 0.5f * (column[mid] + column[mid - 1]);
      }
    }
  }
  return out;
}

TEST(KMeans, BoundsGiveExactlyThePlainAlgorithmsClusters) {
  // Overlapping lobes (many HRDFs near two centroids: the bounds rarely settle a point early)
  // and separated groups with duplicates (empty clusters get repaired), several tau and seeds.
  struct Case {
    HrdfPlane plane;
    std::size_t tau;
    std::uint64_t seed;
  };
  std::vector<Case> cases;
  for (std::uint64_t s = 1; s <= 3; ++s) {
    cases.push_back({lobe_plane(300, 8, 8, s), 2 + 3 * s, s});
    cases.push_back({separated(40, 3, s), 5, s + 10});
  }
  HrdfPlane duplicates(30, 2, 2);
  for (std::size_t i = 0; i < 30; ++i)
    for (float& v : duplicates.hrdf(i)) v = i < 26 ? 1.0f : static_cast<float>(i);
  cases.push_back({std::move(duplicates), 6, 4});
  int iterations = 0;
  for (const Case& c : cases) {
    const Clustering fast = kmeans_l1(as_set(c.plane), {.clusters = c.tau, .seed = c.seed});
    const Clustering plain = plain_kmedians(as_set(c.plane), c.tau, c.seed, 50);
    EXPECT_EQ(fast.cluster_of, plain.cluster_of) << "tau " << c.tau << ", seed " << c.seed;
    EXPECT_EQ(fast.centroids, plain.centroids) << "tau " << c.tau << ", seed " << c.seed;
    EXPECT_EQ(fast.iterations, plain.iterations) << "tau " << c.tau << ", seed " << c.seed;
    iterations += plain.iterations;
  }
  EXPECT_GT(iterations, 3 * static_cast<int>(cases.size())) << "the cases must run several iterations to test the bounds";
}

TEST(KMeans, RecoversSeparatedGroups) {
  const HrdfPlane p = separated(30, 3, 1);
  const Clustering c = kmeans_l1(as_set(p), {.clusters = 3, .seed = 9});
  ASSERT_EQ(c.cluster_of.size(), p.n);
  // Every group maps to one cluster and the three clusters differ.
  std::set<std::uint32_t> ids;
  for (int g = 0; g < 3; ++g) {
    const std::uint32_t id = c.cluster_of[g];
    ids.insert(id);
    for (std::size_t i = g; i < p.n; i += 3) EXPECT_EQ(c.cluster_of[i], id) << i;
  }
  EXPECT_EQ(ids.size(), 3u);
}

TEST(KMeans, CentroidsAreElementwiseMedians) {
  const HrdfPlane p = lobe_plane(60, 8, 4, 2);
  const Clustering c = kmeans_l1(as_set(p), {.clusters = 4, .seed = 3});
  const std::size_t m = p.hrdf_size();
  for (std::uint32_t k = 0; k < 4; ++k) {
    for (std::size_t j = 0; j < m; ++j) {
      std::vector<float> column;
      for (std::size_t i = 0; i < p.n; ++i)
        if (c.cluster_of[i] == k) column.push_back(p.hrdf(i)[j]);
      ASSERT_FALSE(column.empty());
      std::sort(column.begin(), column.end());
      const std::size_t h = column.size() / 2;
      const float median = column.size() % 2 ? column[h] : 0.5f * (column[h - 1] + column[h]);
      // After convergence the centroid equals the median of its members.
      EXPECT_NEAR(c.centroids[k * m + j], median, 1e-6f) << "cluster " << k << " value " << j;
    }
  }
}

TEST(KMeans, EveryAssignmentIsToTheNearestCentroidInL1) {
  const HrdfPlane p = lobe_plane(80, 8, 4, 5);
  const Clustering c = kmeans_l1(as_set(p), {.clusters = 5, .seed = 1});
  const std::size_t m = p.hrdf_size();
  for (std::size_t i = 0; i < p.n; ++i) {
    auto dist = [&](std::uint32_t k) {
      double d = 0;
      for (std::size_t j = 0; j < m; ++j) d += std::abs(static_cast<double>(p.hrdf(i)[j]) - c.centroids[k * m + j]);
      return d;
    };
    for (std::uint32_t k = 0; k < 5; ++k) EXPECT_LE(dist(c.cluster_of[i]), dist(k) + 1e-6);
  }
}

TEST(KMeans, DeterministicBySeedAndThreadCount) {
  const HrdfPlane p = lobe_plane(200, 8, 8, 4);
  const Clustering one = kmeans_l1(as_set(p), {.clusters = 6, .seed = 11, .threads = 1});
  const Clustering two = kmeans_l1(as_set(p), {.clusters = 6, .seed = 11, .threads = 2});
  EXPECT_EQ(one.cluster_of, two.cluster_of);
  EXPECT_EQ(one.centroids, two.centroids);
  const Clustering other = kmeans_l1(as_set(p), {.clusters = 6, .seed = 12, .threads = 2});
  EXPECT_NE(one.centroids, other.centroids);
}

TEST(KMeans, DuplicatesAndEmptyClustersStillGiveTauNonEmptyClusters) {
  // 20 identical HRDFs and 2 distinct ones, tau = 4: seeding must not pick a duplicate twice
  // and the empty-cluster repair must fill every cluster.
  HrdfPlane p(22, 2, 2);
  for (std::size_t i = 0; i < 20; ++i)
    for (float& v : p.hrdf(i)) v = 1.0f;
  for (float& v : p.hrdf(20)) v = 5.0f;
  for (float& v : p.hrdf(21)) v = 9.0f;
  const Clustering c = kmeans_l1(as_set(p), {.clusters = 4, .seed = 2});
  std::vector<int> members(4, 0);
  for (auto id : c.cluster_of) ++members[id];
  for (int k = 0; k < 4; ++k) EXPECT_GT(members[k], 0) << "cluster " << k;
}

TEST(KMeans, SeedingPicksDistinctFarApartPoints) {
  const HrdfPlane p = separated(10, 4, 6);
  const auto seeds = kmeanspp_seed(as_set(p), 4, 3);
  ASSERT_EQ(seeds.size(), 4u);
  std::set<std::size_t> groups;
  for (auto s : seeds) groups.insert(s % 4);
  // Distance-proportional sampling makes picking two seeds in one tight group very unlikely.
  EXPECT_EQ(groups.size(), 4u);
}

TEST(KMeans, RejectsBadTau) {
  const HrdfPlane p = lobe_plane(10, 4, 4, 1);
  try {
    kmeans_l1(as_set(p), {.clusters = 11});
    FAIL() << "tau > n accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tau = 11"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("10 HRDFs"), std::string::npos) << e.what();
  }
  EXPECT_THROW(kmeans_l1(as_set(p), {.clusters = 0}), std::invalid_argument);
  EXPECT_THROW(kmeanspp_seed(as_set(p), 0, 1), std::invalid_argument);
  EXPECT_NO_THROW(kmeans_l1(as_set(p), {.clusters = 10}));
}

} // namespace
} // namespace slf::cook
