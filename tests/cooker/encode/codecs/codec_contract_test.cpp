// SPDX-License-Identifier: Apache-2.0
// The same contract checks on every row of the codec registry (STYLE.md 5): a new codec
// gets them by being registered.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "cooker/test_data.h"
#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/encode/encode_plane.h"
#include "slf/cook/measure/metrics.h"
#include "slf/decode/decode.h"

namespace slf::cook {
namespace {

using testing::lobe_plane;

TEST(CodecRegistry, HasOneRowPerMethodInOrder) {
  const auto codecs = all_codecs();
  ASSERT_EQ(codecs.size(), static_cast<std::size_t>(kMethodCount));
  for (int m = 0; m < kMethodCount; ++m) {
    EXPECT_EQ(codecs[m]->method(), static_cast<Method>(m));
    EXPECT_EQ(&codec_for(static_cast<Method>(m)), codecs[m]);
    EXPECT_EQ(find_codec(codecs[m]->name()), codecs[m]);
  }
  EXPECT_EQ(find_codec("jpeg"), nullptr);
}

class CodecContract : public ::testing::TestWithParam<Method> {
protected:
  const Codec& codec() const { return codec_for(GetParam()); }
  static CodecParams params() { return {.k = 6, .t = 6, .epsilon = 0.0, .peak = 4.0, .ksvd_iterations = 4}; }
  static std::vector<std::uint32_t> ids(std::size_t n) {
    std::vector<std::uint32_t> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint32_t>(i % 2);
    return out;
  }
};

TEST_P(CodecContract, OutputValidatesAndSampleDecodeMatchesHrdfDecode) {
  const HrdfPlane p = lobe_plane(40, 8, 8, 11);
  const EncodedPlane e = encode_plane(p, ids(p.n), codec(), params());
  ASSERT_EQ(validate(e), "");
  EXPECT_EQ(e.method, GetParam());
  std::vector<float> full(p.hrdf_size());
  for (std::size_t i = 0; i < p.n; i += 7) {
    decode_hrdf(e, i, full);
    for (int a = 0; a < p.m1; ++a)
      for (int b = 0; b < p.m2; ++b) EXPECT_NEAR(decode_sample(e, i, a, b), full[a * p.m2 + b], 1e-5f);
  }
}

// A codec-independent floor; each codec's own tests pin its quality far more tightly.
TEST_P(CodecContract, ReconstructsMostOfTheEnergy) {
  const HrdfPlane p = lobe_plane(40, 8, 8, 12);
  const EncodedPlane e = encode_plane(p, ids(p.n), codec(), params());
  double total = 0.0;
  for (float v : p.values) total += static_cast<double>(v) * v;
  const PlaneMetrics m = compare_encoded(p, e, 4.0);
  EXPECT_LT(m.sum_squared_error, 0.5 * total) << codec().name();
  EXPECT_TRUE(std::isfinite(m.psnr_eq5));
}

TEST_P(CodecContract, DeterministicForAnyThreadCount) {
  const HrdfPlane p = lobe_plane(40, 8, 8, 13);
  const EncodedPlane one = encode_plane(p, ids(p.n), codec(), params(), {.seed = 3, .threads = 1});
  const EncodedPlane two = encode_plane(p, ids(p.n), codec(), params(), {.seed = 3, .threads = 2});
  EXPECT_EQ(one.dictionary, two.dictionary);
  EXPECT_EQ(one.coefficients, two.coefficients);
  EXPECT_EQ(one.exemplar_of, two.exemplar_of);
}

TEST_P(CodecContract, ByteCostIsPositiveAndGrowsWithCoefficients) {
  const HrdfPlane p = lobe_plane(40, 8, 8, 14);
  CodecParams small = params(), large = params();
  small.t = small.k = 3;
  large.t = large.k = 8;
  const std::size_t a = codec().byte_cost(encode_plane(p, ids(p.n), codec(), small));
  const std::size_t b = codec().byte_cost(encode_plane(p, ids(p.n), codec(), large));
  EXPECT_GT(a, 0u);
  EXPECT_GT(b, a);
  // Never below the fp16 coefficient payload alone.
  const EncodedPlane e = encode_plane(p, ids(p.n), codec(), large);
  EXPECT_GE(codec().byte_cost(e), e.coefficients.size() * 2);
}

TEST_P(CodecContract, RejectsZeroCoefficients) {
  CodecParams p = params();
  p.t = 0;
  p.k = 0;
  EXPECT_THROW(codec().check(p, 8, 8), std::invalid_argument);
}

// Every registered codec, from the registry itself: a new row gets these checks.
INSTANTIATE_TEST_SUITE_P(AllCodecs, CodecContract, ::testing::ValuesIn([] {
                           std::vector<Method> all;
                           for (const Codec* c : all_codecs()) all.push_back(c->method());
                           return all;
                         }()),
                         [](const auto& info) { return std::string(method_name(info.param)); });

} // namespace
} // namespace slf::cook
