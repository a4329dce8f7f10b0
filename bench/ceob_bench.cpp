// SPDX-License-Identifier: Apache-2.0
// slf-ceob-bench: where CEOB's encoding time goes on a baked object, and what training did per
// cluster (docs/codecs.md, "Training, measured"). Reads a RawSlf cache entry (slf-cook --cache
// writes them), clusters each plane as a cook does, then per plane and cluster trains with a
// trace (levels, sweeps, whether the memberships became binary, the refinement's sweeps and
// gain, whether the singular-basis start was kept, seconds). The whole object is encoded first,
// as slf-cook would (its encode time, bytes and Eq. 5 PSNR, annealing included); the
// per-cluster training runs afterwards without the annealing memo, and --then-error re-encodes
// through it. Absolute times drift on a shared machine: compare runs of one build, or variants
// measured back to back.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "slf/cook/bake/raw_slf_cache.h"
#include "slf/cook/encode/codecs/ceob.h"
#include "slf/cook/encode/encode_object.h"
#include "slf/cook/common/random.h"

namespace {

using namespace slf;
using namespace slf::cook;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"slf-ceob-bench: CEOB training and encoding, measured on one baked object"};
  std::string input;
  std::size_t clusters = 8;
  std::uint32_t exemplars = 16;
  std::vector<std::uint32_t> sparsity{16, 8, 8};
  double epsilon = 0.0, train_fraction = 0.5, membership_tolerance = CodecParams{}.membership_tolerance;
  std::vector<double> then_errors;
  bool chroma_subsample = false, per_cluster = true;
  int threads = 0;
  app.add_option("rawslf", input, "a .rawslf cache entry")->required()->check(CLI::ExistingFile);
  app.add_option("--clusters", clusters, "tau")->capture_default_str();
  app.add_option("--exemplars", exemplars, "k")->capture_default_str();
  app.add_option("--sparsity", sparsity, "t per plane (Y Cb Cr)")->expected(3)->capture_default_str();
  app.add_option("--error", epsilon, "epsilon")->capture_default_str();
  app.add_option("--train-fraction", train_fraction, "CEOB training fraction")->capture_default_str();
  app.add_option("--membership-tolerance", membership_tolerance, "training stops when ||M - round(M)||^2 / n is below this")
      ->capture_default_str();
  app.add_flag("--chroma-subsample", chroma_subsample, "encode Cb and Cr at half angular resolution");
  app.add_option("--then-error", then_errors,
                 "re-encode at these epsilons afterwards (an error slider: annealing is reused)")->delimiter(',');
  app.add_option("--threads", threads, "0: all cores")->capture_default_str();
  app.add_flag("!--no-trace", per_cluster, "skip the per-cluster training table");
  CLI11_PARSE(app, argc, argv);

  RawSlfCacheLoad load = load_raw_slf_file(input);
  if (!load.slf) {
    fmt::print(stderr, "{}: {}\n", input, load.miss_reason);
    return 1;
  }
  const RawSlf& raw = *load.slf;
  ObjectEncodeParams params;
  params.method = Method::ceob;
  params.clusters = std::min(clusters, raw.n);
  params.options = {.seed = 1, .threads = threads, .round_to_fp16 = true};
  for (int p = 0; p < 3; ++p) {
    CodecParams& c = params.planes[p].codec;
    c = ceob_codec().resolve({.t = sparsity[static_cast<std::size_t>(p)], .k = exemplars, .epsilon = epsilon});
    c.storage_fp16 = true;
    c.train_fraction = train_fraction;
    c.membership_tolerance = membership_tolerance;
    c.peak = raw.peak;
    params.planes[p].subsample_2x = p > 0 && chroma_subsample;
  }
  fmt::print("object '{}': {} HRDFs of {}x{}, tau {}, k {}, t {}/{}/{}, epsilon {}, train fraction {}\n", raw.name, raw.n,
             raw.planes[0].m1, raw.planes[0].m2, params.clusters, exemplars, sparsity[0], sparsity[1], sparsity[2], epsilon,
             train_fraction);

  const auto cluster_start = Clock::now();
  const ObjectClusters ids = cluster_object(raw, params);
  fmt::print("clustering: {:.2f} s\n", seconds_since(cluster_start));

  const EncodedObject encoded = encode_object(raw, params, ids);
  fmt::print("\nencode (training + encoding, {} threads): {:.2f} s\n", threads == 0 ? std::string("all") : std::to_string(threads),
             encoded.seconds);
  fmt::print("bytes {} (raw fp16 {}, {:.1f}:1); Eq. 5 PSNR Y {:.2f} Cb {:.2f} Cr {:.2f} RGB {:.2f} dB\n",
             encoded.total_bytes(), raw_bytes_fp16(raw), static_cast<double>(raw_bytes_fp16(raw)) / encoded.total_bytes(),
             encoded.metrics[0].psnr_eq5, encoded.metrics[1].psnr_eq5, encoded.metrics[2].psnr_eq5, encoded.rgb.psnr_eq5);
  if (per_cluster) {
    fmt::print("\n{:<5} {:>7} {:>6} {:>6} {:>7} {:>9} {:>10} {:>7} {:>9} {:>6} {:>8}\n", "plane", "cluster", "HRDFs", "train",
               "levels", "sweeps", "binarity", "refine", "gain dB", "start", "seconds");
    double total = 0.0;
    int sweeps = 0;
    for (int p = 0; p < 3; ++p) {
      HrdfPlane storage;
      const HrdfPlane& plane = params.planes[p].subsample_2x ? (storage = downsample_2x(raw.planes[p])) : raw.planes[p];
      for (std::size_t c = 0; c < params.clusters; ++c) {
        std::vector<float> gathered;
        for (std::size_t i = 0; i < plane.n; ++i)
          if (ids[p][i] == c) {
            const auto h = plane.hrdf(i);
            gathered.insert(gathered.end(), h.begin(), h.end());
          }
        if (gathered.empty()) continue;
        const HrdfSet set{gathered, plane.m1, plane.m2};
        CeobTrace trace;
        const auto t0 = Clock::now();
        // Afresh (no memo): the encode above annealed these clusters already.
        train_ceob(set, params.planes[p].codec, derive_seed(params.options.seed, c), &trace, false, false);
        const double s = seconds_since(t0);
        total += s;
        sweeps += trace.sweeps;
        // The refinement's gain on the whole cluster, as a ratio of its errors before and after.
        const double gain = trace.refine_after > 0.0 ? 10.0 * std::log10(trace.refine_before / trace.refine_after) : 0.0;
        fmt::print("{:<5} {:>7} {:>6} {:>6} {:>7} {:>9} {:>10.2e} {:>6}{} {:>9.2f} {:>6} {:>8.3f}\n", kPlaneNames[p], c,
                   set.count(), trace.training_size, trace.levels, trace.sweeps, trace.binariness, trace.refine_sweeps,
                   trace.refine_converged ? " " : "+", gain, trace.kept_start ? "kept" : "-", s);
      }
    }
    fmt::print("training, one thread: {:.2f} s, {} sweeps in all (refine: + where it stopped at its cap)\n", total, sweeps);
  }

  for (const double e : then_errors) {
    ObjectEncodeParams again = params;
    for (PlaneParams& pp : again.planes) pp.codec.epsilon = e;
    const EncodedObject re = encode_object(raw, again, ids);
    fmt::print("re-encode at epsilon {}: {:.2f} s, bytes {}, RGB {:.2f} dB, t mean Y {:.2f}\n", e, re.seconds, re.total_bytes(),
               re.rgb.psnr_eq5, static_cast<double>(re.planes[0].coefficients.size()) / static_cast<double>(re.planes[0].n()));
  }
  return 0;
}
