// SPDX-License-Identifier: Apache-2.0
// K-Means++ seeding and k-medians under the L1 norm (the paper, Section 2).
#include "slf/cook/cluster/kmeans.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "slf/cook/common/random.h"

namespace slf::cook {
namespace {

double l1_distance(std::span<const float> a, std::span<const float> b) {
  double d = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) d += std::abs(static_cast<double>(a[j]) - b[j]);
  return d;
}

int arena_threads(int threads) {
  return threads > 0 ? threads : tbb::task_arena::automatic;
}

// Draws an index with probability proportional to weight (all weights >= 0); index 0 when
// every weight is zero (the caller handles that case).
std::size_t sample_proportional(const std::vector<double>& weight, Rng& rng) {
  double total = 0.0;
  for (double w : weight) total += w;
  if (!(total > 0.0)) return 0;
  const double target = rng.uniform() * total;
  double acc = 0.0;
  std::size_t last_positive = 0;
  for (std::size_t i = 0; i < weight.size(); ++i) {
    if (weight[i] <= 0.0) continue;
    acc += weight[i];
    last_positive = i;
    if (acc > target) return i;
  }
  return last_positive;
}

} // namespace

std::vector<std::size_t> kmeanspp_seed(const HrdfSet& data, std::size_t count, std::uint64_t seed) {
  const std::size_t n = data.count();
  if (count == 0) throw std::invalid_argument("K-Means++: the number of seeds must be at least 1");
  if (count > n)
    throw std::invalid_argument(fmt::format("K-Means++: cannot pick {} seeds from {} HRDFs", count, n));
  Rng rng(seed);
  std::vector<std::size_t> chosen;
  chosen.reserve(count);
  chosen.push_back(static_cast<std::size_t>(rng.below(n)));
  // nearest[i]: L1 distance to the nearest chosen seed; -1 marks chosen ones so they are
  // never drawn twice, even when the data has duplicates.
  std::vector<double> nearest(n);
  for (std::size_t i = 0; i < n; ++i) nearest[i] = l1_distance(data.hrdf(i), data.hrdf(chosen[0]));
  nearest[chosen[0]] = -1.0;
  while (chosen.size() < count) {
    // The paper's Section 2 samples proportionally to the distance (not its square, as in
    // Arthur & Vassilvitskii's L2 setting): the L1 analogue. Chosen seeds weigh 0.
    std::vector<double> weight(n);
    for (std::size_t i = 0; i < n; ++i) weight[i] = std::max(nearest[i], 0.0);
    std::size_t next = sample_proportional(weight, rng);
    if (nearest[next] < 0.0) { // all remaining distances are zero: take the first untaken
      next = static_cast<std::size_t>(std::find_if(nearest.begin(), nearest.end(), [](double d) { return d >= 0.0; }) -
                                      nearest.begin());
    }
    chosen.push_back(next);
    const std::span<const float> c = data.hrdf(next);
    for (std::size_t i = 0; i < n; ++i)
      if (nearest[i] >= 0.0) nearest[i] = std::min(nearest[i], l1_distance(data.hrdf(i), c));
    nearest[next] = -1.0;
  }
  return chosen;
}

Clustering kmeans_l1(const HrdfSet& data, const KMeansParams& params) {
  const std::size_t n = data.count();
  const std::size_t tau = params.clusters;
  const std::size_t m = data.hrdf_size();
  if (tau == 0) throw std::invalid_argument("clustering: tau (clusters) must be at least 1");
  if (tau > n)
    throw std::invalid_argument(fmt::format("clustering: tau = {} clusters exceeds the {} HRDFs to cluster", tau, n));
  if (params.max_iterations < 1)
    throw std::invalid_argument(fmt::format("clustering: max_iterations = {} must be at least 1", params.max_iterations));

  Clustering out;
  out.centroids.resize(tau * m);
  const std::vector<std::size_t> seeds = kmeanspp_seed(data, tau, params.seed);
  for (std::size_t c = 0; c < tau; ++c)
    std::copy_n(data.hrdf(seeds[c]).begin(), m, out.centroids.begin() + static_cast<std::ptrdiff_t>(c * m));

  const auto centroid = [&](std::size_t c) { return std::span<const float>(out.centroids.data() + c * m, m); };
  out.cluster_of.assign(n, 0);
  std::vector<double> distance(n, 0.0);
  tbb::task_arena arena(arena_threads(params.threads));

  for (int iteration = 0; iteration < params.max_iterations; ++iteration) {
    // Assignment: each HRDF independently to its nearest centroid (ties to the lower id),
    // so the result does not depend on how the range is split between threads.
    bool changed = false;
    std::vector<std::uint32_t> assignment(n);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          double best = std::numeric_limits<double>::infinity();
          std::uint32_t best_c = 0;
          for (std::size_t c = 0; c < tau; ++c) {
            const double d = l1_distance(data.hrdf(i), centroid(c));
            if (d < best) {
              best = d;
              best_c = static_cast<std::uint32_t>(c);
            }
          }
          assignment[i] = best_c;
          distance[i] = best;
        }
      });
    });
    for (std::size_t i = 0; i < n; ++i) changed |= assignment[i] != out.cluster_of[i];
    out.cluster_of = std::move(assignment);
    out.iterations = iteration + 1;

    // Empty clusters: move the HRDF farthest from its centroid (taken from a cluster with
    // more than one member) into it, so tau clusters always come out.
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

    // Update: the element-wise median minimises the summed L1 distance (k-medians).
    std::vector<std::vector<std::size_t>> index(tau);
    for (std::size_t i = 0; i < n; ++i) index[out.cluster_of[i]].push_back(i);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, tau, [&](std::size_t c) {
        std::vector<float> column(index[c].size());
        float* dst = out.centroids.data() + c * m;
        for (std::size_t j = 0; j < m; ++j) {
          for (std::size_t k = 0; k < index[c].size(); ++k) column[k] = data.hrdf(index[c][k])[j];
          const std::size_t mid = column.size() / 2;
          std::nth_element(column.begin(), column.begin() + static_cast<std::ptrdiff_t>(mid), column.end());
          float median = column[mid];
          if (column.size() % 2 == 0) { // mean of the two middle values: order-independent
            const float lower = *std::max_element(column.begin(), column.begin() + static_cast<std::ptrdiff_t>(mid));
            median = 0.5f * (median + lower);
          }
          dst[j] = median;
        }
      });
    });
  }

  out.cost = 0.0;
  for (std::size_t i = 0; i < n; ++i) out.cost += l1_distance(data.hrdf(i), centroid(out.cluster_of[i]));
  return out;
}

} // namespace slf::cook
