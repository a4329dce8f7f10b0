// SPDX-License-Identifier: Apache-2.0
#include "slf/core/encoded_plane.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "slf/decode/decode.h"

namespace slf {
namespace {

// A hand-made CEOB plane: one cluster (its mean zero), k = 2 exemplar pairs, 4x2 HRDFs.
// Exemplar 0 is the identity pair, so H = S; exemplar 1 swaps rows of U.
EncodedPlane tiny_ceob() {
  EncodedPlane p;
  p.method = Method::ceob;
  p.m1 = 4;
  p.m2 = 2;
  p.atoms = 2;
  p.cluster_of = {0, 0};
  p.dictionary.assign(8, 0.0f); // the cluster mean
  for (int a = 0; a < 2; ++a) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) p.dictionary.push_back(a == 0 ? (r == c ? 1.0f : 0.0f) : (r == 3 - c ? 1.0f : 0.0f));
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) p.dictionary.push_back(r == c ? 1.0f : 0.0f);
  }
  p.dictionary_offset = {0, p.dictionary.size()};
  p.exemplar_of = {0, 1};
  p.coefficients = {{ceob_index(1, 0), 3.0f}, {ceob_index(3, 1), -1.5f}, {ceob_index(0, 0), 2.0f}};
  p.coefficient_offset = {0, 2, 3};
  return p;
}

TEST(EncodedPlane, ValidHandMadePlaneDecodes) {
  const EncodedPlane p = tiny_ceob();
  ASSERT_EQ(validate(p), "");
  // HRDF 0 (identity pair): S itself.
  EXPECT_FLOAT_EQ(decode_sample(p, 0, 1, 0), 3.0f);
  EXPECT_FLOAT_EQ(decode_sample(p, 0, 3, 1), -1.5f);
  EXPECT_FLOAT_EQ(decode_sample(p, 0, 0, 0), 0.0f);
  // HRDF 1: U(xi1, r) = 1 where r = 3 - xi1, so S(0,0) lands at row 3.
  EXPECT_FLOAT_EQ(decode_sample(p, 1, 3, 0), 2.0f);
  EXPECT_FLOAT_EQ(decode_sample(p, 1, 0, 0), 0.0f);
}

// H = mu + U S V^T: the cluster mean adds to every HRDF of its cluster, value by value.
TEST(EncodedPlane, TheClusterMeanAddsToEveryHrdf) {
  EncodedPlane p = tiny_ceob();
  for (int j = 0; j < 8; ++j) p.dictionary[static_cast<std::size_t>(j)] = 0.25f * static_cast<float>(j + 1);
  ASSERT_EQ(validate(p), "");
  EXPECT_TRUE(has_cluster_means(p));
  EXPECT_FALSE(has_cluster_means(tiny_ceob()));
  EXPECT_FLOAT_EQ(decode_sample(p, 0, 1, 0), 3.0f + 0.25f * 3); // mu(1, 0) is value 2
  EXPECT_FLOAT_EQ(decode_sample(p, 0, 0, 0), 0.25f);
  EXPECT_FLOAT_EQ(decode_sample(p, 1, 3, 0), 2.0f + 0.25f * 7);
  std::vector<float> full(p.hrdf_size());
  decode_hrdf(p, 1, full);
  for (int a = 0; a < p.m1; ++a)
    for (int b = 0; b < p.m2; ++b) EXPECT_FLOAT_EQ(full[static_cast<std::size_t>(a * p.m2 + b)], decode_sample(p, 1, a, b));
}

TEST(EncodedPlane, SampleDecoderEqualsHrdfDecoder) {
  const EncodedPlane p = tiny_ceob();
  std::vector<float> full(p.hrdf_size());
  for (std::size_t i = 0; i < p.n(); ++i) {
    decode_hrdf(p, i, full);
    for (int a = 0; a < p.m1; ++a)
      for (int b = 0; b < p.m2; ++b) EXPECT_FLOAT_EQ(full[a * p.m2 + b], decode_sample(p, i, a, b));
  }
}

TEST(EncodedPlane, SubsampledPlaneDecodesAtFullResolution) {
  EncodedPlane p = tiny_ceob();
  p.subsample = 2;
  ASSERT_EQ(validate(p), "");
  std::vector<float> full(static_cast<std::size_t>(p.full_m1() * p.full_m2()));
  decode_hrdf(p, 0, full);
  // Full-res cell (3, 1) is encoded cell (1, 0).
  EXPECT_FLOAT_EQ(full[3 * p.full_m2() + 1], 3.0f);
  EXPECT_FLOAT_EQ(decode_sample(p, 0, 3, 1), 3.0f);
  EXPECT_FLOAT_EQ(decode_sample(p, 0, 7, 3), -1.5f);
}

TEST(EncodedPlane, CpcaDecodeIsMeanPlusProjection) {
  EncodedPlane p;
  p.method = Method::cpca;
  p.m1 = 2;
  p.m2 = 2;
  p.atoms = 1;
  p.cluster_of = {0};
  p.dictionary = {1, 2, 3, 4, /* V(alpha, 0) */ 0.5f, 0.5f, 0.5f, 0.5f};
  p.dictionary_offset = {0, 8};
  p.coefficients = {{0, 2.0f}};
  p.coefficient_offset = {0, 1};
  ASSERT_EQ(validate(p), "");
  EXPECT_FLOAT_EQ(decode_sample(p, 0, 1, 0), 3.0f + 1.0f);
}

TEST(EncodedPlane, ValidateRejectsEachKindOfDamage) {
  const EncodedPlane good = tiny_ceob();
  auto broken = [&](auto&& damage) {
    EncodedPlane p = good;
    damage(p);
    return validate(p);
  };
  EXPECT_NE(broken([](EncodedPlane& p) { p.cluster_of[1] = 1; }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.exemplar_of[0] = 2; }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.exemplar_of.pop_back(); }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.coefficients[0].index = ceob_index(4, 0); }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.coefficients[0].index = ceob_index(0, 2); }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.coefficients[0].value = std::numeric_limits<float>::quiet_NaN(); }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.coefficient_offset[1] = 7; }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.coefficient_offset.back() = 2; }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.dictionary.pop_back(); }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.dictionary[3] = std::numeric_limits<float>::infinity(); }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.m1 = 0; }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.subsample = 3; }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.atoms = 0; }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.method = static_cast<Method>(9); }), "");
  EXPECT_NE(broken([](EncodedPlane& p) { p.dictionary_offset = {}; }), "");
  const std::string message = broken([](EncodedPlane& p) { p.exemplar_of[1] = 5; });
  EXPECT_NE(message.find("HRDF 1"), std::string::npos) << message;
}

TEST(EncodedPlane, ValidateCapsShBasisFunctions) {
  // The SH decoder evaluates at most (kShMaxBand+1)^2 functions: a hostile atom count must not
  // let a coefficient index past that.
  EncodedPlane p;
  p.method = Method::sh;
  p.m1 = 4;
  p.m2 = 4;
  p.atoms = 1000;
  p.cluster_of = {0};
  p.dictionary_offset = {0, 0};
  p.coefficients = {{500, 1.0f}};
  p.coefficient_offset = {0, 1};
  EXPECT_NE(validate(p).find("exceed the 256 that SH allows"), std::string::npos) << validate(p);
  p.atoms = 256;
  p.coefficients = {{255, 1.0f}};
  EXPECT_EQ(validate(p), "");
}

TEST(EncodedPlane, DictionarySizes) {
  EXPECT_EQ(dictionary_size(Method::ceob, 32, 16, 16), 512u + 16u * (32 * 32 + 16 * 16)); // the mean, then 16 pairs
  EXPECT_EQ(dictionary_size(Method::cpca, 32, 16, 8), 512u * 9);
  EXPECT_EQ(dictionary_size(Method::ksvd, 32, 16, 64), 512u * 64);
  EXPECT_EQ(dictionary_size(Method::sh, 32, 16, 16), 0u);
  EXPECT_EQ(method_name(Method::ceob), "ceob");
  EXPECT_EQ(method_name(Method::ksvd), "ksvd");
}

} // namespace
} // namespace slf
