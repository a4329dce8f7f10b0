// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/cook/target_search.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace slf::cook {
namespace {

// Below this epsilon the next step is 0 (keep every coefficient up to t): geometric steps
// never reach it, and thresholds this small keep t coefficients on any real HRDF anyway.
constexpr double kSmallestEpsilon = 1e-6;
constexpr double kEpsilonStep = 4.0;     // bracketing: about 12 dB of PSNR a step
constexpr double kBudgetStart = 1e-3;    // a budget's first threshold after epsilon = 0 missed

// The trial closest to meeting the target, where none did: the highest PSNR (then the fewest
// bytes), or the fewest bytes (then the highest PSNR).
std::size_t closest(const QualityTarget& target, const std::vector<TargetTrial>& trials) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < trials.size(); ++i) {
    const TargetTrial &a = trials[i], &b = trials[best];
    const bool better = target.kind == QualityTarget::Kind::psnr
                            ? (a.psnr > b.psnr || (a.psnr == b.psnr && a.bytes < b.bytes))
                            : (a.bytes < b.bytes || (a.bytes == b.bytes && a.psnr > b.psnr));
    if (better) best = i;
  }
  return best;
}

} // namespace

const char* target_key(QualityTarget::Kind kind) { return kind == QualityTarget::Kind::psnr ? "target_psnr" : "budget"; }

bool meets(const QualityTarget& target, const TargetTrial& trial) {
  return target.kind == QualityTarget::Kind::psnr ? trial.psnr >= target.value
                                                  : static_cast<double>(trial.bytes) <= target.value;
}

TargetSearch search_epsilon(const QualityTarget& target, std::size_t hrdf_values,
                            const std::function<TargetTrial(double)>& encode) {
  TargetSearch s;
  const bool psnr = target.kind == QualityTarget::Kind::psnr;
  // A PSNR target meets at small epsilon (and misses above the boundary), a budget at large.
  std::optional<std::size_t> in, out; // the meeting trial nearest the boundary, the missing one
  const auto run = [&](double epsilon) {
    TargetTrial t = encode(epsilon);
    t.knob = epsilon;
    s.trials.push_back(t);
    const std::size_t i = s.trials.size() - 1;
    const bool ok = meets(target, t);
    std::optional<std::size_t>& side = ok ? in : out;
    // Keep the trial nearest the boundary on each side: for a PSNR the largest meeting and the
    // smallest missing epsilon, for a budget the reverse.
    const bool nearer = !side || ((ok == psnr) ? epsilon > s.trials[*side].knob : epsilon < s.trials[*side].knob);
    if (nearer) side = i;
    return ok;
  };

  // The first guess for a PSNR: every HRDF at exactly its threshold, an RMSE of epsilon * peak
  // per value, gives Eq. 5 = -20 log10(epsilon) - 10 log10(m1 m2) (metrics.h). HRDFs that t
  // caps miss their threshold, so the answer is usually below it. A budget starts with the
  // best quality there is (epsilon = 0), which may already fit.
  double epsilon = 0.0;
  if (psnr) {
    const double guess = std::pow(10.0, -(target.value + 10.0 * std::log10(static_cast<double>(std::max<std::size_t>(hrdf_values, 1)))) / 20.0);
    epsilon = std::clamp(guess, kSmallestEpsilon, 1.0);
  }
  // Bracket: step away from the side the last trial fell on until the other side is seen.
  for (;;) {
    const bool ok = run(epsilon);
    if (in && out) break;
    const bool up = ok == psnr; // a met PSNR may loosen; a missed budget must
    double next = epsilon == 0.0 ? kBudgetStart : up ? epsilon * kEpsilonStep : epsilon / kEpsilonStep;
    if (up && epsilon >= 1.0) break; // the loosest threshold there is
    if (!up && epsilon == 0.0) break; // the tightest
    if (next > 1.0) next = 1.0;
    if (!up && next < kSmallestEpsilon) next = 0.0;
    epsilon = next;
  }
  // Bisect in log epsilon between the two sides; a side at 0 counts as kSmallestEpsilon (the
  // geometric midpoint of 0 and anything is 0).
  while (in && out && s.trials.size() < kMaxEpsilonTrials) {
    const double a = s.trials[*in].knob, b = s.trials[*out].knob;
    const double lo = std::max(std::min(a, b), kSmallestEpsilon), hi = std::max(a, b);
    if (hi / lo <= kEpsilonResolution) break;
    run(std::sqrt(lo * hi));
  }
  s.met = in.has_value();
  s.chosen = in ? *in : closest(target, s.trials);
  return s;
}

TargetSearch search_sparsity(const QualityTarget& target, std::uint32_t max_t,
                             const std::function<TargetTrial(std::uint32_t)>& encode) {
  TargetSearch s;
  const bool psnr = target.kind == QualityTarget::Kind::psnr;
  max_t = std::max<std::uint32_t>(max_t, 1);
  const auto run = [&](std::uint32_t t) {
    TargetTrial trial = encode(t);
    trial.knob = t;
    s.trials.push_back(trial);
    return meets(target, trial);
  };
  const auto index_of = [&](std::uint32_t t) {
    for (std::size_t i = 0; i < s.trials.size(); ++i)
      if (s.trials[i].knob == t) return i;
    return s.trials.size(); // untried (cannot be returned: callers pass tried values)
  };
  // A PSNR meets from some t up to max_t: the smallest such t. A budget fits from 1 up to
  // some t: the largest. max_t first, since it settles the common cases (an unreachable PSNR,
  // a budget that t already fits) in one trial.
  const bool max_ok = run(max_t);
  if (psnr ? !max_ok : max_ok) {
    s.met = max_ok;
    s.chosen = 0;
    return s;
  }
  // Invariant: t = `ok` meets and t = `miss` does not (0 or max_t + 1 stand for untried ends).
  std::uint32_t ok = psnr ? max_t : 0, miss = psnr ? 0 : max_t;
  while ((psnr ? ok - miss : miss - ok) > 1) {
    const std::uint32_t mid = psnr ? miss + (ok - miss) / 2 : ok + (miss - ok) / 2;
    (run(mid) ? ok : miss) = mid;
  }
  s.met = ok != 0;
  s.chosen = s.met ? index_of(ok) : closest(target, s.trials);
  return s;
}

} // namespace slf::cook
