// SPDX-License-Identifier: Apache-2.0
// The rate-distortion sweep behind `slf-eval` and docs/results.md: every method at every
// coefficient count on one plane (the paper's Figure 4 plots the intensity channel, Y),
// with quality (Eq. 5 and plain PSNR) and storage bytes per row.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "slf/cook/common/progress.h"
#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/encode/encode_object.h"
#include "slf/cook/measure/metrics.h"
#include "slf/core/hrdf_plane.h"

namespace slf::cook {

struct SweepConfig {
  std::vector<Method> methods = all_methods(); // every registered codec, in Method order
  std::vector<std::uint32_t> coefficients{2, 4, 8, 16, 32, 64};
  std::size_t clusters = 8;    // tau, shared by the clustered methods
  std::uint32_t exemplars = 16; // CEOB k (the paper: 16)
  std::uint32_t atoms = 64;     // the dictionary size of methods without exemplars that have one: K-SVD (the paper: 64)
  std::uint32_t ksvd_iterations = 100; // at most (CodecParams::ksvd_iterations)
  double train_fraction = 0.5;
  double epsilon = 0.0; // CEOB's error threshold; 0 keeps exactly t coefficients
  std::uint64_t seed = 1;
  int threads = 0;
  bool fp16 = true; // measure at the storage precision
};

struct SweepRow {
  std::string dataset;
  double roughness = -1.0; // < 0: not a synthetic dataset (blank in CSV)
  Method method = Method::ceob;
  std::uint32_t coefficients = 0;
  double mean_coefficients = 0.0; // stored per HRDF (below `coefficients` where epsilon stops early)
  PlaneMetrics metrics;
  std::size_t bytes = 0;
  double seconds = 0.0; // train + encode
};

// run_sweep's Progress (common/progress.h): stage "sweep", `done` of `total` rows, the row's
// method and coefficient count as the item; return false to cancel (run_sweep then throws
// Cancelled).

// Maps "coefficients" to each method's parameters: CEOB t (k = exemplars), CPCA k, K-SVD
// t (k = atoms), SH t basis functions. Throws std::invalid_argument for a count a method
// cannot take (e.g. t > atoms for K-SVD), naming both.
CodecParams sweep_params(Method method, std::uint32_t coefficients, const SweepConfig& config, double peak);

std::vector<SweepRow> run_sweep(const HrdfPlane& plane, double peak, const std::string& dataset, double roughness,
                                const SweepConfig& config, const Progress& progress = {});

// "roughness,method,coefficients,psnr_eq5,psnr,bytes", one row each. Written to a
// temporary file beside `path` and renamed into place, so a failed run leaves any existing
// file intact. Throws std::runtime_error naming the path on I/O failure.
void write_sweep_csv(const std::filesystem::path& path, const std::vector<SweepRow>& rows);

// A fixed-width table of the rows, grouped by dataset, for terminals.
std::string format_sweep_table(const std::vector<SweepRow>& rows);

// The object report: per-plane metrics and bytes of encode_object for one method.
std::string format_object_report(const std::string& dataset, Method method, const EncodedObject& encoded,
                                  std::size_t raw_bytes);

} // namespace slf::cook
