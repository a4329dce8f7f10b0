// SPDX-License-Identifier: Apache-2.0
// slf-bench: codec speed on the Figure 4 sphere, as one table measured in one run:
// training time per cluster, encode time per HRDF and single-sample decode throughput for
// each method, at (as near as the methods allow) equal bytes, with ratios to CPCA.
// Absolute times drift on a shared machine; the ratios are the result.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/encode/codecs/ceob.h"
#include "slf/cook/encode/encode_plane.h"
#include "slf/cook/eval/evaluation.h"
#include "slf/cook/cluster/kmeans.h"
#include "slf/cook/measure/metrics.h"
#include "slf/cook/common/random.h"
#include "slf/cook/eval/synthetic_fig4.h"
#include "slf/decode/decode.h"

namespace {

using namespace slf;
using namespace slf::cook;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Setting {
  Method method;
  CodecParams params;
  std::uint32_t coefficients;
};

struct Result {
  Setting setting;
  std::size_t bytes = 0;
  double psnr_eq5 = 0.0;
  double train_per_cluster = 0.0; // seconds
  double encode_per_hrdf = 0.0;   // seconds
  double samples_per_second = 0.0;
};

// The sweep's mapping from a coefficient count to each method's parameters.
CodecParams params_for(Method m, std::uint32_t c, std::uint32_t k_ceob, std::uint32_t atoms, double peak) {
  SweepConfig config;
  config.exemplars = k_ceob;
  config.atoms = atoms;
  return sweep_params(m, c, config, peak);
}

// Bytes of an encoding with `per` coefficients for every HRDF: byte costs depend on counts,
// not values, so a zero-filled plane of the right shape stands in for a real encoding.
std::size_t estimated_bytes(Method m, const CodecParams& p, const HrdfPlane& y, const std::vector<std::uint32_t>& ids,
                            std::size_t clusters) {
  const Codec& codec = codec_for(m);
  EncodedPlane shape;
  shape.method = m;
  shape.m1 = y.m1;
  shape.m2 = y.m2;
  shape.atoms = codec.atoms(p);
  shape.cluster_of = codec.uses_clusters() ? ids : std::vector<std::uint32_t>(y.n, 0);
  const std::size_t nclusters = codec.uses_clusters() ? clusters : 1;
  const std::size_t dict = dictionary_size(m, y.m1, y.m2, shape.atoms);
  shape.dictionary.assign(nclusters * dict, 0.0f);
  shape.dictionary_offset.resize(nclusters + 1);
  for (std::size_t c = 0; c <= nclusters; ++c) shape.dictionary_offset[c] = c * dict;
  const std::uint32_t per = m == Method::cpca ? p.k : p.t;
  shape.coefficients.assign(y.n * per, Coefficient{});
  shape.coefficient_offset.resize(y.n + 1);
  for (std::size_t i = 0; i <= y.n; ++i) shape.coefficient_offset[i] = i * per;
  return codec.byte_cost(shape);
}

Result measure(const HrdfPlane& plane, const std::vector<std::uint32_t>& ids, const Setting& s, double peak,
               std::size_t decode_samples) {
  const Codec& codec = codec_for(s.method);
  Result r{s};
  // Gather clusters as encode_plane does, then time train and encode separately, on one thread
  // (per-cluster cost; encode_plane runs clusters in parallel on top of this).
  const std::size_t clusters = codec.uses_clusters() ? *std::max_element(ids.begin(), ids.end()) + 1 : 1;
  std::vector<std::vector<float>> gathered(clusters);
  for (std::size_t i = 0; i < plane.n; ++i) {
    const auto h = plane.hrdf(i);
    auto& g = gathered[codec.uses_clusters() ? ids[i] : 0];
    g.insert(g.end(), h.begin(), h.end());
  }
  std::vector<std::vector<float>> dictionaries(clusters);
  auto t0 = Clock::now();
  // CEOB trains without its annealing memo: the whole-plane encode before this (main) filled it
  // with these very clusters, parameters and seeds, and a memo hit is not training (ceob.h).
  for (std::size_t c = 0; c < clusters; ++c) {
    const HrdfSet set{gathered[c], plane.m1, plane.m2};
    dictionaries[c] = s.method == Method::ceob ? train_ceob(set, s.params, derive_seed(1, c), nullptr, false, /*memo=*/false).values
                                               : codec.train(set, s.params, derive_seed(1, c)).values;
  }
  r.train_per_cluster = seconds_since(t0) / static_cast<double>(clusters);
  t0 = Clock::now();
  std::size_t encoded = 0;
  for (std::size_t c = 0; c < clusters; ++c) {
    const HrdfSet set{gathered[c], plane.m1, plane.m2};
    for (std::size_t k = 0; k < set.count(); ++k, ++encoded) codec.encode(dictionaries[c], set.hrdf(k), s.params, plane.m1, plane.m2);
  }
  r.encode_per_hrdf = seconds_since(t0) / static_cast<double>(encoded);

  const EncodedPlane e = encode_plane(plane, ids, codec, s.params);
  r.bytes = codec.byte_cost(e);
  r.psnr_eq5 = compare_encoded(plane, e, peak).psnr_eq5;

  // Single-sample decode: random (HRDF, cell) lookups, as a renderer would issue them.
  Rng rng(99);
  std::vector<std::uint32_t> hrdf(decode_samples), cell(decode_samples);
  for (std::size_t j = 0; j < decode_samples; ++j) {
    hrdf[j] = static_cast<std::uint32_t>(rng.below(plane.n));
    cell[j] = static_cast<std::uint32_t>(rng.below(plane.hrdf_size()));
  }
  volatile float sink = 0.0f;
  float acc = 0.0f;
  t0 = Clock::now();
  for (std::size_t j = 0; j < decode_samples; ++j)
    acc += decode_sample(e, hrdf[j], static_cast<int>(cell[j]) / plane.m2, static_cast<int>(cell[j]) % plane.m2);
  r.samples_per_second = static_cast<double>(decode_samples) / seconds_since(t0);
  sink = acc;
  (void)sink;
  return r;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"slf-bench: codec training, encoding and decoding speed at equal bytes, with ratios to CPCA"};
  double roughness = 0.05;
  std::size_t clusters = 8;
  std::uint32_t ceob_t = 16, exemplars = 16, atoms = 64;
  std::size_t samples = 2'000'000;
  int spatial = 32;
  app.add_option("--roughness", roughness, "GGX alpha of the Figure 4 sphere")->check(CLI::Range(1e-4, 1.0));
  app.add_option("--clusters", clusters, "tau")->check(CLI::Range(1, 4096));
  app.add_option("--ceob-t", ceob_t, "CEOB coefficients; the other methods are matched to its bytes")->check(CLI::Range(1, 512));
  app.add_option("--exemplars", exemplars, "CEOB k")->check(CLI::Range(1, 1024));
  app.add_option("--atoms", atoms, "K-SVD atoms")->check(CLI::Range(1, 4096));
  app.add_option("--spatial", spatial, "points per side")->check(CLI::Range(2, 256));
  app.add_option("--samples", samples, "decode samples per method")->check(CLI::Range(1000, 100000000));
  CLI11_PARSE(app, argc, argv);

  const auto gen0 = Clock::now();
  const RawSlf slf = make_fig4_sphere({.roughness = roughness, .spatial = spatial});
  const HrdfPlane& y = slf.plane(PlaneId::y);
  fmt::print("Figure 4 sphere, alpha {:g}: {} HRDFs of {}x{} (generated in {:.1f} s), tau = {}\n", roughness, y.n, y.m1,
             y.m2, seconds_since(gen0), clusters);
  const std::vector<std::uint32_t> ids = kmeans_l1(HrdfSet{y.values, y.m1, y.m2}, {.clusters = clusters}).cluster_of;

  // CEOB sets the byte budget; every other method takes the coefficient count whose bytes
  // come closest (K-SVD's 64-atom dictionaries alone may exceed it: then its smallest t).
  const Setting ceob{Method::ceob, params_for(Method::ceob, ceob_t, exemplars, atoms, slf.peak), ceob_t};
  // The whole plane as the cooker runs it: all clusters in parallel on every core.
  const auto whole0 = Clock::now();
  const EncodedPlane ceob_plane = encode_plane(y, ids, codec_for(Method::ceob), ceob.params);
  const double whole = seconds_since(whole0);
  fmt::print("CEOB train + encode of the whole plane (encode_plane, {} clusters, all cores): {:.2f} s\n", clusters, whole);
  const std::size_t budget = codec_for(Method::ceob).byte_cost(ceob_plane);
  std::vector<Setting> settings{ceob};
  // K-SVD may also shrink its dictionary (4..atoms atoms) to fit the budget.
  for (Method m : {Method::cpca, Method::sh, Method::ksvd}) {
    Setting best{m, {}, 0};
    std::size_t best_gap = std::numeric_limits<std::size_t>::max();
    std::vector<std::uint32_t> atom_choices{atoms};
    if (m == Method::ksvd)
      for (std::uint32_t a = 4; a < atoms; a *= 2) atom_choices.push_back(a);
    for (std::uint32_t a : atom_choices) {
      const std::uint32_t max_c = m == Method::ksvd ? a : (m == Method::sh ? 256u : 128u);
      for (std::uint32_t c = 1; c <= max_c; ++c) {
        const CodecParams p = params_for(m, c, exemplars, a, slf.peak);
        const std::size_t bytes = estimated_bytes(m, p, y, ids, clusters);
        const std::size_t gap = bytes > budget ? bytes - budget : budget - bytes;
        if (gap < best_gap) {
          best_gap = gap;
          best = {m, p, c};
        }
      }
    }
    settings.push_back(best);
  }

  std::vector<Result> results;
  for (const Setting& s : settings) results.push_back(measure(y, ids, s, slf.peak, samples));
  const Result& cpca = *std::find_if(results.begin(), results.end(), [](const Result& r) { return r.setting.method == Method::cpca; });

  fmt::print("\n{:<6} {:>4} {:>6} {:>10} {:>9} {:>14} {:>8} {:>14} {:>8} {:>14} {:>8}\n", "method", "k", "coeffs", "bytes",
             "PSNR Eq.5", "train/cluster", "vs CPCA", "encode/HRDF", "vs CPCA", "decode/s", "vs CPCA");
  for (const Result& r : results) {
    fmt::print("{:<6} {:>4} {:>6} {:>10} {:>9.2f} {:>12.3f} s {:>7.2f}x {:>11.1f} us {:>7.2f}x {:>12.3g} {:>7.2f}x\n",
               method_name(r.setting.method), r.setting.method == Method::sh ? 0u : r.setting.params.k, r.setting.coefficients, r.bytes, r.psnr_eq5, r.train_per_cluster,
               r.train_per_cluster / std::max(cpca.train_per_cluster, 1e-12), r.encode_per_hrdf * 1e6,
               r.encode_per_hrdf / std::max(cpca.encode_per_hrdf, 1e-12), r.samples_per_second,
               r.samples_per_second / cpca.samples_per_second);
  }
  fmt::print("\nRatios: time ratios > 1 are slower than CPCA; decode/s ratios > 1 are faster.\n");

  // Equal quality: the fewest CPCA components that reach CEOB's PSNR (CPCA's error shrinks
  // monotonically with k, so bisect), and the decode speed of both there.
  const Result& ceob_result = results.front();
  std::uint32_t lo = 1, hi = static_cast<std::uint32_t>(y.hrdf_size());
  while (lo < hi) {
    const std::uint32_t mid = (lo + hi) / 2;
    const CodecParams p = params_for(Method::cpca, mid, exemplars, atoms, slf.peak);
    const double psnr = compare_encoded(y, encode_plane(y, ids, codec_for(Method::cpca), p), slf.peak).psnr_eq5;
    if (psnr >= ceob_result.psnr_eq5) hi = mid; else lo = mid + 1;
  }
  const Result matched =
      measure(y, ids, {Method::cpca, params_for(Method::cpca, lo, exemplars, atoms, slf.peak), lo}, slf.peak, samples);
  fmt::print("\nAt equal quality (PSNR Eq.5 >= {:.2f} dB): CEOB t = {} decodes {:.3g} samples/s in {} bytes; CPCA needs "
             "k = {} ({:.2f} dB, {} bytes) and decodes {:.3g} samples/s: CEOB/CPCA = {:.2f}x\n",
             ceob_result.psnr_eq5, ceob_t, ceob_result.samples_per_second, ceob_result.bytes, lo, matched.psnr_eq5,
             matched.bytes, matched.samples_per_second, ceob_result.samples_per_second / matched.samples_per_second);
  return 0;
}
