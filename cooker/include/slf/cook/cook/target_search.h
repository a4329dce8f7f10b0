// SPDX-License-Identifier: Apache-2.0
// The target mode (slf-cook --target-psnr / --budget, the editor's Target control): instead of
// a fixed epsilon or t, the user gives an object a quality or a size, and the cook searches the
// one knob that trades them:
//   CEOB        epsilon, the error threshold of its greedy nullification (the paper's variable
//               number of coefficients per HRDF; t stays the cap): for a PSNR the largest
//               epsilon that meets it (the fewest coefficients), for a budget the smallest that
//               fits (the best quality);
//   CPCA, SH,   t, the coefficients per HRDF (Y's t; Cb and Cr keep their ratio to it), at
//   K-SVD       most the t given: for a PSNR the smallest t that meets it, for a budget the
//               largest t that fits.
// Every trial is a complete, ordinary encoding at that knob value (through the encoding
// cache), so a cook given the chosen epsilon or t explicitly writes the same bytes as the
// target cook, and the same target always finds the same value (the search is deterministic).
//
// The search assumes quality falls and bytes shrink as epsilon grows (and the reverse for t),
// which holds up to training noise; it never returns an untried value, and where no value meets
// the target it returns the closest one and says so (met = false).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace slf::cook {

struct QualityTarget {
  enum class Kind { psnr, bytes };
  Kind kind = Kind::psnr;
  // psnr: the object's RGB Eq. 5 PSNR in dB, at least this; bytes: its encoding (the three
  // planes' stored bytes, Codec::byte_cost) at most this.
  double value = 0.0;
  friend bool operator==(const QualityTarget&, const QualityTarget&) = default;
};

// "target_psnr" or "budget", the config key and report field of each kind.
const char* target_key(QualityTarget::Kind kind);

struct TargetTrial {
  double knob = 0.0; // epsilon, or Y's t
  double psnr = 0.0; // RGB Eq. 5
  std::size_t bytes = 0;
};

struct TargetSearch {
  std::vector<TargetTrial> trials; // in the order they ran
  std::size_t chosen = 0;          // index into trials
  bool met = false;
  const TargetTrial& result() const { return trials[chosen]; }
};

// Whether a trial meets the target.
bool meets(const QualityTarget& target, const TargetTrial& trial);

// Runs `encode` at each epsilon the search needs (each value once) and returns, to within a
// factor of kEpsilonResolution, the largest epsilon in [0, 1] whose encoding meets a PSNR
// target, or the smallest whose encoding fits a budget.
// `encode` may throw (Cancelled, errors): the search does not catch.
inline constexpr double kEpsilonResolution = 1.05;
inline constexpr std::size_t kMaxEpsilonTrials = 16;
TargetSearch search_epsilon(const QualityTarget& target, std::size_t hrdf_values,
                            const std::function<TargetTrial(double epsilon)>& encode);

// The same over t in [1, max_t]: the smallest t meeting a PSNR, the largest fitting a budget.
TargetSearch search_sparsity(const QualityTarget& target, std::uint32_t max_t,
                             const std::function<TargetTrial(std::uint32_t t)>& encode);

} // namespace slf::cook
