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

double l1_distance(std::span<const float> a, std::span<const float> b) {
  // Eight running sums, not one: a single sum is a chain of dependent additions (four cycles
  // each), which made clustering most of a CPCA re-cook after a change of tau. The
  // order is fixed, so the distance, and every clustering, is the same on every machine.
  constexpr std::size_t kLanes = 8;
  double lane[kLanes] = {};
  const std::size_t whole = a.size() - a.size() % kLanes;
  for (std::size_t j = 0; j < whole; j += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) lane[l] += std::abs(static_cast<double>(a[j + l]) - b[j + l]);
  double d = ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
  for (std::size_t j = whole; j < a.size(); ++j) d += std::abs(static_cast<double>(a[j]) - b[j]);
  return d;
}

namespace {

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
    // Each distance on its own, so threads change nothing; seeding CEOB's training half of a
    // one-cluster object (the paper's ring: 8 192 picks of 16 384 HRDFs) is n^2/2 distances.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        if (nearest[i] >= 0.0) nearest[i] = std::min(nearest[i], l1_distance(data.hrdf(i), c));
    });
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
  tbb::task_arena arena(arena_threads(params.threads));

  // Hamerly's bounds (Hamerly 2010), valid because L1 is a metric: upper[i] >= the distance to
  // the assigned centroid, lower[i] <= the distance to every other one. Where upper < lower no
  // other centroid can be as close, so the full scan would give the same assignment and is
  // skipped; after an update the bounds widen by how far the centroids moved. The assignments
  // (and so the clusters) are exactly those of the plain algorithm: a bound only skips a scan
  // whose result is already certain. kMargin absorbs the rounding of the summed distances
  // (about 512 terms x 1e-16 relative), far inside it.
  constexpr double kMargin = 1e-9;
  const auto certain = [&](double upper, double lower) { return upper * (1.0 + kMargin) < lower * (1.0 - kMargin); };
  std::vector<double> upper(n, std::numeric_limits<double>::infinity()), lower(n, 0.0);
  std::vector<double> shift(tau, 0.0);   // how far each centroid moved in the last update
  std::vector<char> moved(tau, 1);       // whether its members changed since its last median
  std::vector<std::uint32_t> assignment(n, 0);

  for (int iteration = 0; iteration < params.max_iterations; ++iteration) {
    // Assignment: each HRDF independently to its nearest centroid (ties to the lower id),
    // so the result does not depend on how the range is split between threads.
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          if (iteration > 0) {
            if (certain(upper[i], lower[i])) continue;
            upper[i] = l1_distance(data.hrdf(i), centroid(assignment[i])); // tighten, then test again
            if (certain(upper[i], lower[i])) continue;
          }
          double best = std::numeric_limits<double>::infinity(), second = best;
          std::uint32_t best_c = 0;
          for (std::size_t c = 0; c < tau; ++c) {
            const double d = l1_distance(data.hrdf(i), centroid(c));
            if (d < best) {
              second = best;
              best = d;
              best_c = static_cast<std::uint32_t>(c);
            } else if (d < second) {
              second = d;
            }
          }
          assignment[i] = best_c;
          upper[i] = best;
          lower[i] = second;
        }
      });
    });
    bool changed = false;
    std::fill(moved.begin(), moved.end(), 0);
    for (std::size_t i = 0; i < n; ++i)
      if (assignment[i] != out.cluster_of[i] || iteration == 0) {
        changed = true;
        moved[assignment[i]] = 1;
        moved[out.cluster_of[i]] = 1;
      }
    out.cluster_of = assignment;
    out.iterations = iteration + 1;

    // Empty clusters: move the HRDF farthest from its centroid (taken from a cluster with
    // more than one member) into it, so tau clusters always come out. Rare: the distances are
    // measured exactly here rather than read off the bounds.
    std::vector<std::size_t> members(tau, 0);
    for (std::uint32_t c : out.cluster_of) ++members[c];
    if (std::find(members.begin(), members.end(), std::size_t{0}) != members.end()) {
      for (std::size_t i = 0; i < n; ++i) upper[i] = l1_distance(data.hrdf(i), centroid(out.cluster_of[i]));
      for (std::size_t c = 0; c < tau; ++c) {
        if (members[c] != 0) continue;
        std::size_t far = n;
        for (std::size_t i = 0; i < n; ++i)
          if (members[out.cluster_of[i]] > 1 && (far == n || upper[i] > upper[far])) far = i;
        --members[out.cluster_of[far]];
        moved[out.cluster_of[far]] = 1;
        out.cluster_of[far] = static_cast<std::uint32_t>(c);
        upper[far] = 0.0;
        lower[far] = 0.0; // its bounds say nothing now: rescan it next time
        ++members[c];
        moved[c] = 1;
        changed = true;
      }
      assignment = out.cluster_of;
    }
    if (!changed && iteration > 0) break;

    // Update: the element-wise median minimises the summed L1 distance (k-medians). A cluster
    // whose members did not change keeps its median.
    std::vector<std::vector<std::size_t>> index(tau);
    for (std::size_t i = 0; i < n; ++i) index[out.cluster_of[i]].push_back(i);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, tau, [&](std::size_t c) {
        shift[c] = 0.0;
        if (!moved[c]) return;
        // The members' values direction by direction, gathered in one pass over each member
        // (reading one value per member per direction missed the cache on every read).
        const std::size_t nc = index[c].size();
        std::vector<float> columns(nc * m), old(centroid(c).begin(), centroid(c).end());
        for (std::size_t k = 0; k < nc; ++k) {
          const std::span<const float> h = data.hrdf(index[c][k]);
          for (std::size_t j = 0; j < m; ++j) columns[j * nc + k] = h[j];
        }
        // The medians in blocks of directions, which the other threads take too: split over
        // clusters alone, the largest (41 % of the Figure 4 sphere) kept one core busy while
        // the other idled. Each direction's median is computed alone: the same bits however
        // the blocks are shared out.
        float* dst = out.centroids.data() + c * m;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m, 64), [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t j = r.begin(); j != r.end(); ++j) {
            const auto column = columns.begin() + static_cast<std::ptrdiff_t>(j * nc);
            const std::size_t mid = nc / 2;
            std::nth_element(column, column + static_cast<std::ptrdiff_t>(mid), column + static_cast<std::ptrdiff_t>(nc));
            float median = column[static_cast<std::ptrdiff_t>(mid)];
            if (nc % 2 == 0) { // mean of the two middle values: order-independent
              const float lower_middle = *std::max_element(column, column + static_cast<std::ptrdiff_t>(mid));
              median = 0.5f * (median + lower_middle);
            }
            dst[j] = median;
          }
        });
        shift[c] = l1_distance(old, centroid(c));
      });
    });
    // Widen the bounds by the moves: the assigned centroid by its own shift, every other by at
    // most the largest shift among the others.
    std::size_t first = 0;
    for (std::size_t c = 1; c < tau; ++c)
      if (shift[c] > shift[first]) first = c;
    double second_shift = 0.0;
    for (std::size_t c = 0; c < tau; ++c)
      if (c != first) second_shift = std::max(second_shift, shift[c]);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t a = out.cluster_of[i];
      upper[i] += shift[a];
      lower[i] -= a == first ? second_shift : shift[first];
    }
  }

  out.cost = 0.0;
  for (std::size_t i = 0; i < n; ++i) out.cost += l1_distance(data.hrdf(i), centroid(out.cluster_of[i]));
  return out;
}

} // namespace slf::cook
