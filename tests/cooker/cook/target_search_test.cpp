// SPDX-License-Identifier: Apache-2.0
// The target mode's searches on functions whose answer is known: the boundary found to the
// stated resolution, on the right side of it, each value tried once, within the trial cap, and
// the closest trial (met = false) where no value meets the target.
#include "slf/cook/cook/target_search.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

namespace slf::cook {
namespace {

// An Eq. 5-like curve: every HRDF at its threshold gives -20 log10(epsilon) - 10 log10(m),
// capped by what t allows (80 dB at epsilon = 0).
TargetTrial curve(double epsilon, std::size_t m) {
  const double psnr = epsilon == 0.0 ? 80.0 : std::min(80.0, -20.0 * std::log10(epsilon) - 10.0 * std::log10(double(m)));
  return {0.0, psnr, static_cast<std::size_t>(100000.0 / (1.0 + 1e4 * epsilon))};
}

template <class Knob>
void expect_each_value_once(const TargetSearch& s) {
  std::set<Knob> seen;
  for (const TargetTrial& t : s.trials) EXPECT_TRUE(seen.insert(static_cast<Knob>(t.knob)).second) << "tried twice: " << t.knob;
}

TEST(TargetSearch, EpsilonForAPsnrIsTheLargestThatMeetsIt) {
  const std::size_t m = 512;
  const double target = 55.0;
  const double boundary = std::pow(10.0, -(target + 10.0 * std::log10(double(m))) / 20.0);
  for (const double shift : {1.0, 0.01, 37.0}) { // the first guess exact, far too loose, far too tight
    const TargetSearch s = search_epsilon({QualityTarget::Kind::psnr, target}, m, [&](double e) { return curve(e * shift, m); });
    ASSERT_TRUE(s.met) << shift;
    const double chosen = s.result().knob * shift;
    EXPECT_GE(s.result().psnr, target);
    EXPECT_LE(chosen, boundary * (1 + 1e-12));
    EXPECT_GE(chosen, boundary / kEpsilonResolution) << shift;
    EXPECT_LE(s.trials.size(), kMaxEpsilonTrials);
    expect_each_value_once<double>(s);
  }
}

TEST(TargetSearch, AnUnreachablePsnrReturnsTheBestTrialAndSaysSo) {
  const TargetSearch s = search_epsilon({QualityTarget::Kind::psnr, 95.0}, 512, [](double e) { return curve(e, 512); });
  EXPECT_FALSE(s.met);
  EXPECT_EQ(s.result().psnr, 80.0); // the most there is, and of those the fewest bytes
  for (const TargetTrial& t : s.trials) {
    EXPECT_LE(t.psnr, s.result().psnr);
    if (t.psnr == s.result().psnr) EXPECT_GE(t.bytes, s.result().bytes);
  }
}

TEST(TargetSearch, EpsilonForABudgetIsTheSmallestThatFits) {
  // bytes = 1e5 / (1 + 1e4 epsilon): 20 000 bytes at epsilon = 4e-4.
  const TargetSearch s = search_epsilon({QualityTarget::Kind::bytes, 20000.0}, 512, [](double e) { return curve(e, 512); });
  ASSERT_TRUE(s.met);
  EXPECT_LE(s.result().bytes, 20000u);
  EXPECT_GE(s.result().knob, 4e-4 * (1 - 1e-9));
  EXPECT_LE(s.result().knob, 4e-4 * kEpsilonResolution);
  expect_each_value_once<double>(s);

  // A budget epsilon = 0 already fits costs one trial; one nothing fits returns the smallest.
  const TargetSearch loose = search_epsilon({QualityTarget::Kind::bytes, 1e6}, 512, [](double e) { return curve(e, 512); });
  EXPECT_TRUE(loose.met);
  EXPECT_EQ(loose.trials.size(), 1u);
  EXPECT_EQ(loose.result().knob, 0.0);
  const TargetSearch tight = search_epsilon({QualityTarget::Kind::bytes, 5.0}, 512, [](double e) { return curve(e, 512); });
  EXPECT_FALSE(tight.met);
  EXPECT_EQ(tight.result().knob, 1.0);
}

TEST(TargetSearch, SparsityIsTheSmallestTMeetingAPsnrOrTheLargestFittingABudget) {
  const auto trial = [](std::uint32_t t) { return TargetTrial{0.0, 2.0 * t, 100u * t}; };
  for (std::uint32_t cap : {1u, 2u, 7u, 32u, 100u}) {
    for (std::uint32_t want = 1; want <= cap; ++want) {
      const TargetSearch p = search_sparsity({QualityTarget::Kind::psnr, 2.0 * want - 0.5}, cap, trial);
      ASSERT_TRUE(p.met);
      EXPECT_EQ(p.result().knob, want) << "cap " << cap;
      EXPECT_LE(p.trials.size(), 2 + static_cast<std::size_t>(std::log2(cap)));
      expect_each_value_once<std::uint32_t>(p);
      const TargetSearch b = search_sparsity({QualityTarget::Kind::bytes, 100.0 * want + 50.0}, cap, trial);
      ASSERT_TRUE(b.met);
      EXPECT_EQ(b.result().knob, want) << "cap " << cap;
      expect_each_value_once<std::uint32_t>(b);
    }
    const TargetSearch far = search_sparsity({QualityTarget::Kind::psnr, 2.0 * cap + 1.0}, cap, trial);
    EXPECT_FALSE(far.met);
    EXPECT_EQ(far.result().knob, cap);
    EXPECT_EQ(far.trials.size(), 1u);
    const TargetSearch small = search_sparsity({QualityTarget::Kind::bytes, 50.0}, cap, trial);
    EXPECT_FALSE(small.met);
    EXPECT_EQ(small.result().knob, 1u);
  }
}

} // namespace
} // namespace slf::cook
