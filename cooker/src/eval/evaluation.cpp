// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/eval/evaluation.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/cluster/kmeans.h"

#include "slf/cook/write/staged_file.h"

namespace slf::cook {

CodecParams sweep_params(Method method, std::uint32_t coefficients, const SweepConfig& config, double peak) {
  // The sweep's "coefficients" are each method's t (Codec::resolve: CPCA's k = t); its k is
  // the exemplar count for a method with exemplars, else the dictionary's atoms (Figure 4:
  // 16 exemplar pairs, 64 K-SVD atoms).
  const Codec& codec = codec_for(method);
  const std::uint32_t k = method_traits(method).has_exemplars ? config.exemplars : config.atoms;
  CodecParams p = codec.resolve({.t = coefficients, .k = k, .default_t = coefficients, .epsilon = config.epsilon});
  p.peak = peak;
  p.train_fraction = config.train_fraction;
  p.ksvd_iterations = config.ksvd_iterations;
  return p;
}

std::vector<SweepRow> run_sweep(const HrdfPlane& plane, double peak, const std::string& dataset, double roughness,
                                const SweepConfig& config, const Progress& progress) {
  // Validate every row's parameters before any work, so a bad flag fails in milliseconds.
  for (Method m : config.methods)
    for (std::uint32_t c : config.coefficients) codec_for(m).check(sweep_params(m, c, config, peak), plane.m1, plane.m2);

  const Clustering clustering =
      kmeans_l1(HrdfSet{plane.values, plane.m1, plane.m2},
                {.clusters = config.clusters, .seed = config.seed, .threads = config.threads});
  const EncodeOptions options{.seed = config.seed, .threads = config.threads, .round_to_fp16 = config.fp16};
  std::vector<SweepRow> rows;
  const std::size_t total = config.methods.size() * config.coefficients.size();
  for (Method m : config.methods) {
    const Codec& codec = codec_for(m);
    for (std::uint32_t c : config.coefficients) {
      const auto start = std::chrono::steady_clock::now();
      const EncodedPlane e = encode_plane(plane, clustering.cluster_of, codec, sweep_params(m, c, config, peak), options);
      SweepRow row;
      row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      row.dataset = dataset;
      row.roughness = roughness;
      row.method = m;
      row.coefficients = c;
      row.metrics = compare_encoded(plane, e, peak);
      row.mean_coefficients = static_cast<double>(e.coefficients.size()) / static_cast<double>(e.n());
      row.bytes = codec.byte_cost(e);
      rows.push_back(row);
      if (progress && !progress({"sweep", fmt::format("{} {}", method_name(row.method), row.coefficients), rows.size(), total}))
        throw Cancelled("sweep", rows.size(), total);
    }
  }
  return rows;
}

void write_sweep_csv(const std::filesystem::path& path, const std::vector<SweepRow>& rows) {
  std::string csv = "roughness,method,coefficients,psnr_eq5,psnr,bytes\n";
  for (const SweepRow& r : rows) {
    const std::string roughness = r.roughness < 0.0 ? std::string() : fmt::format("{:g}", r.roughness);
    csv += fmt::format("{},{},{},{:.4f},{:.4f},{}\n", roughness, method_name(r.method), r.coefficients,
                       r.metrics.psnr_eq5, r.metrics.psnr, r.bytes);
  }
  write_file_atomically(path, std::as_bytes(std::span(csv))); // staged: an old CSV survives a failure
}

std::string format_sweep_table(const std::vector<SweepRow>& rows) {
  std::string out;
  std::string current;
  for (const SweepRow& r : rows) {
    if (r.dataset != current) {
      current = r.dataset;
      out += fmt::format("\n{}\n{:<6} {:>6} {:>7} {:>10} {:>9} {:>11} {:>8}\n", current, "method", "coeffs", "stored",
                         "PSNR Eq.5", "PSNR", "bytes", "seconds");
    }
    out += fmt::format("{:<6} {:>6} {:>7.2f} {:>10.2f} {:>9.2f} {:>11} {:>8.2f}\n", method_name(r.method), r.coefficients,
                       r.mean_coefficients, r.metrics.psnr_eq5, r.metrics.psnr, r.bytes, r.seconds);
  }
  return out;
}

std::string format_object_report(const std::string& dataset, Method method, const EncodedObject& e, std::size_t raw_bytes) {
  std::string out = fmt::format("{} — {} (τ per plane = {})\n{:<6} {:>4} {:>4} {:>4} {:>10} {:>9} {:>10} {:>8}\n", dataset,
                                method_name(method), e.planes[0].clusters(), "plane", "k", "t", "sub", "PSNR Eq.5",
                                "PSNR", "bytes", "ratio");
  static constexpr const char* names[3] = {"Y", "Cb", "Cr"};
  for (int p = 0; p < 3; ++p) {
    const EncodedPlane& pl = e.planes[p];
    const std::size_t plane_raw = raw_bytes / 3;
    std::size_t t_max = 0;
    for (std::size_t i = 0; i < pl.n(); ++i) t_max = std::max(t_max, pl.coefficient_count(i));
    out += fmt::format("{:<6} {:>4} {:>4} {:>4} {:>10.2f} {:>9.2f} {:>10} {:>7.1f}x\n", names[p], pl.atoms, t_max,
                       pl.subsample == 2 ? "2x" : "-", e.metrics[p].psnr_eq5, e.metrics[p].psnr, e.bytes[p],
                       static_cast<double>(plane_raw) / static_cast<double>(std::max<std::size_t>(e.bytes[p], 1)));
  }
  out += fmt::format("{:<6} {:>14} {:>10.2f} {:>9.2f} {:>10} {:>7.1f}x  ({:.2f} s)\n", "RGB", "", e.rgb.psnr_eq5,
                     e.rgb.psnr, e.total_bytes(),
                     static_cast<double>(raw_bytes) / static_cast<double>(std::max<std::size_t>(e.total_bytes(), 1)),
                     e.seconds);
  return out;
}

} // namespace slf::cook
