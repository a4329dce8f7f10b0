// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/common/random.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

namespace slf::cook {
namespace {

TEST(Random, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

TEST(Random, GoldenValuesPinTheStream) {
  // The cooker promises identical output across platforms for a seed: pin the generator with
  // literal values (recorded once from this implementation; a change to xoshiro256**, its
  // seeding, the uniform or normal transforms, below() or derive_seed shows up here).
  Rng r(1);
  EXPECT_EQ(r.next(), 0xB3F2AF6D0FC710C5ull);
  EXPECT_EQ(r.next(), 0x853B559647364CEAull);
  EXPECT_EQ(r.next(), 0x92F89756082A4514ull);
  EXPECT_EQ(r.uniform(), 0.39132860204190445);
  EXPECT_EQ(r.normal(), 0.95829714609573535);
  EXPECT_EQ(r.below(1000), 286u);
  EXPECT_EQ(derive_seed(1, 2, 3), 0xA236022F19FE209Eull);
  std::uint64_t s = 0;
  EXPECT_EQ(splitmix64(s), 0xE220A8397B1DCDAFull); // splitmix64's published first output for 0
}

TEST(Random, UniformAndNormalMoments) {
  Rng r(7);
  double sum = 0, sum2 = 0, nsum = 0, nsum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
    const double g = r.normal();
    nsum += g;
    nsum2 += g * g;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - 0.25, 1.0 / 12.0, 0.003);
  EXPECT_NEAR(nsum / n, 0.0, 0.01);
  EXPECT_NEAR(nsum2 / n, 1.0, 0.01);
}

TEST(Random, BelowCoversRangeAndStaysInIt) {
  Rng r(3);
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 1000; ++i) {
    const auto x = r.below(7);
    ASSERT_LT(x, 7u);
    seen.insert(x);
  }
  EXPECT_EQ(seen.size(), 7u);
}

TEST(Random, DerivedSeedsDiffer) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t a = 0; a < 100; ++a)
    for (std::uint64_t b = 0; b < 10; ++b) seeds.insert(derive_seed(5, a, b));
  EXPECT_EQ(seeds.size(), 1000u);
}

} // namespace
} // namespace slf::cook
