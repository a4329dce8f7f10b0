// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/encode/codecs/ceob.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "cooker/test_data.h"
#include "slf/cook/encode/encode_plane.h"
#include "slf/cook/measure/metrics.h"
#include "slf/decode/decode.h"
#include "slf/core/lod.h"

namespace slf::cook {
namespace {

using testing::as_set;
using testing::lobe_plane;
using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr int kM1 = 16, kM2 = 8;

CodecParams small_params() { return {.k = 4, .t = 8, .epsilon = 0.0, .peak = 4.0}; }

// Stored at the storage scale (codec.h): sqrt(m1) U and sqrt(m2) V with U, V orthogonal.
TEST(Ceob, TrainedExemplarsAreOrthogonal) {
  const HrdfPlane p = lobe_plane(48, kM1, kM2, 1);
  const CodecParams params = small_params();
  const std::vector<float> dict = train_ceob(as_set(p), params, 7).values;
  ASSERT_EQ(dict.size(), dictionary_size(Method::ceob, kM1, kM2, params.k));
  const std::size_t pair = kM1 * kM1 + kM2 * kM2, mean = kM1 * kM2; // the mean comes first
  for (std::uint32_t a = 0; a < params.k; ++a) {
    const Eigen::Map<const RowMatrix> u(dict.data() + mean + a * pair, kM1, kM1);
    const Eigen::Map<const RowMatrix> v(dict.data() + mean + a * pair + kM1 * kM1, kM2, kM2);
    EXPECT_LT((u.cast<double>().transpose() * u.cast<double>() / kM1 - Eigen::MatrixXd::Identity(kM1, kM1)).norm(), 1e-5);
    EXPECT_LT((v.cast<double>().transpose() * v.cast<double>() / kM2 - Eigen::MatrixXd::Identity(kM2, kM2)).norm(), 1e-5);
  }
}

// The annealing memo (ceob.h): a hit gives exactly what annealing afresh gives, at every epsilon,
// and every input annealing reads is in its key: after the memo holds the base cluster's pairs,
// changing any one of them (t, k, the training fraction, the membership tolerance, the seed, one
// value of the data) must give the fresh result for the changed input, not the stored one.
TEST(Ceob, AnnealingMemoGivesWhatAnnealingAfreshGives) {
  HrdfPlane p = lobe_plane(40, kM1, kM2, 11);
  const CodecParams base = small_params();
  const std::uint64_t seed = 5;
  const auto same = [&](const HrdfPlane& data, const CodecParams& params, std::uint64_t s, const char* what) {
    const TrainedDictionary fresh = train_ceob(as_set(data), params, s, nullptr, false, /*memo=*/false);
    const TrainedDictionary first = train_ceob(as_set(data), params, s);  // stores, or hits
    const TrainedDictionary second = train_ceob(as_set(data), params, s); // hits
    EXPECT_EQ(first.values, fresh.values) << what;
    EXPECT_EQ(second.values, fresh.values) << what;
    EXPECT_EQ(second.useful, fresh.useful) << what;
  };
  same(p, base, seed, "the base cluster");
  const auto changed = [&](auto edit, const char* what) {
    CodecParams c = base;
    edit(c);
    same(p, c, seed, what);
  };
  for (const double epsilon : {1e-4, 1e-3, 1e-2}) // epsilon-only changes hit, finished afresh
    changed([&](CodecParams& c) { c.epsilon = epsilon; }, "another epsilon");
  changed([](CodecParams& c) { c.t = 5; }, "t");
  changed([](CodecParams& c) { c.k = 3; }, "k");
  changed([](CodecParams& c) { c.train_fraction = 0.8; }, "train_fraction");
  changed([](CodecParams& c) { c.membership_tolerance = 0.05; }, "membership_tolerance");
  same(p, base, seed + 1, "seed");
  HrdfPlane q = p;
  q.values[17] *= 1.5f;
  same(q, base, seed, "one value of the data");
  // The recorded trace anneals afresh and agrees too.
  CeobTrace trace;
  EXPECT_EQ(train_ceob(as_set(p), base, seed, &trace, true).values, train_ceob(as_set(p), base, seed).values);
  EXPECT_FALSE(trace.free_energy.empty());
}

// The preview (CodecParams::anneal = false): the singular-basis start that training begins
// from, orthogonal, with no level annealed; training never loses to it on its cluster (it keeps
// the start where the start is better), and a preview leaves the memo alone.
TEST(Ceob, PreviewIsTheStartTrainingImprovesOn) {
  const HrdfPlane p = lobe_plane(48, kM1, kM2, 21);
  CodecParams preview = small_params();
  preview.anneal = false;
  CeobTrace trace;
  const TrainedDictionary start = train_ceob(as_set(p), preview, 9, &trace);
  EXPECT_EQ(trace.levels, 0);
  EXPECT_EQ(trace.sweeps, 0);
  EXPECT_TRUE(trace.kept_start);
  EXPECT_EQ(trace.training_size, ceob_training_size(p.n, preview));
  const std::size_t pair = kM1 * kM1 + kM2 * kM2, mean = kM1 * kM2;
  ASSERT_EQ(start.values.size(), mean + pair * preview.k);
  for (std::uint32_t a = 0; a < preview.k; ++a) {
    const Eigen::Map<const RowMatrix> u(start.values.data() + mean + a * pair, kM1, kM1);
    EXPECT_LT((u.cast<double>().transpose() * u.cast<double>() / kM1 - Eigen::MatrixXd::Identity(kM1, kM1)).norm(), 1e-5);
  }
  const TrainedDictionary trained = train_ceob(as_set(p), small_params(), 9, nullptr, false, /*memo=*/false);
  EXPECT_NE(start.values, trained.values) << "training changed nothing on this cluster: the test says nothing";
  // Encoded whole, as one cluster: the squared error of each (no fp16 rounding, training's own
  // objective).
  const std::vector<std::uint32_t> one_cluster(p.n, 0);
  const auto squared_error = [&](const CodecParams& params) {
    const EncodedPlane e = encode_plane(p, one_cluster, ceob_codec(), params, {.seed = 9, .round_to_fp16 = false});
    return compare_encoded(p, e, params.peak).sum_squared_error;
  };
  const double start_error = squared_error(preview), trained_error = squared_error(small_params());
  EXPECT_LE(trained_error, start_error * (1.0 + 1e-6)) << "training lost to its own start";
  EXPECT_LT(trained_error, start_error) << "training did not improve on the start: the test says nothing";
  // The memo holds no preview: annealing afterwards gives what annealing afresh does.
  EXPECT_EQ(train_ceob(as_set(p), small_params(), 9).values, trained.values);
}

// The preview is exactly the start training begins from: on a cluster where training keeps its
// start (two distinct HRDFs, k = 2: each start pair is exact, docs/codecs.md), the trained
// dictionary and the preview are the same values.
TEST(Ceob, PreviewEqualsTheStartTrainingKeeps) {
  const HrdfPlane lobes = lobe_plane(2, kM1, kM2, 5);
  HrdfPlane p(24, kM1, kM2);
  for (std::size_t i = 0; i < p.n; ++i) std::copy_n(lobes.hrdf(i % 2).begin(), p.hrdf_size(), p.hrdf(i).begin());
  CodecParams params{.k = 2, .t = 8, .epsilon = 0.0, .peak = 4.0};
  // Without cluster means: less the mean, the two HRDFs are one difference and its negative,
  // where training ties its start instead of keeping it (the means' own tests are below).
  params.cluster_means = false;
  CeobTrace trace;
  const TrainedDictionary trained = train_ceob(as_set(p), params, 3, &trace, false, /*memo=*/false);
  ASSERT_TRUE(trace.kept_start) << "training did not keep its start here: the test says nothing";
  ASSERT_GT(trace.sweeps, 0);
  params.anneal = false;
  const TrainedDictionary preview = train_ceob(as_set(p), params, 3);
  EXPECT_EQ(preview.values, trained.values);
  EXPECT_EQ(preview.useful, trained.useful);
}

// Datasets for the cluster means: a near-constant emitter (a bright constant plus a faint
// glossy part, like the content scene's ceiling light), the lobes, and single spikes of either
// sign at scattered positions (each 1-sparse in the identity pair; less their mean, none is).
HrdfPlane near_constant_plane(std::size_t n) {
  HrdfPlane p = lobe_plane(n, kM1, kM2, 31);
  for (float& v : p.values) v = 3.0f + 0.02f * v;
  return p;
}
HrdfPlane spike_plane(std::size_t n) {
  HrdfPlane p(n, kM1, kM2);
  std::fill(p.values.begin(), p.values.end(), 0.0f);
  for (std::size_t i = 0; i < n; ++i)
    p.at(i, static_cast<int>((7 * i) % kM1), static_cast<int>((3 * i) % kM2)) = (i % 2 ? -1.0f : 1.0f) * (1.0f + 0.1f * static_cast<float>(i % 5));
  return p;
}

// `p` encoded as one cluster, stored at fp16 or not.
EncodedPlane one_cluster(const HrdfPlane& p, const CodecParams& params, bool fp16) {
  return encode_plane(p, std::vector<std::uint32_t>(p.n, 0), ceob_codec(), params, {.seed = 9, .round_to_fp16 = fp16});
}
double squared_error(const HrdfPlane& p, const EncodedPlane& e) { return compare_encoded(p, e, 1.0).sum_squared_error; }

// Not in the paper (docs/codecs.md, "Cluster means"): at fp16 an exemplar pair reconstructs even
// a constant HRDF only to the rounding of its factors, while a stored mean is exact to its own
// rounding. A near-constant cluster is then encoded less its mean, an order of magnitude better.
TEST(Ceob, ClusterMeansMakeANearConstantClusterNearlyExact) {
  const HrdfPlane p = near_constant_plane(48);
  CodecParams with = small_params(), without = small_params();
  with.storage_fp16 = without.storage_fp16 = true; // as encode_plane sets it
  without.cluster_means = false;
  const EncodedPlane a = one_cluster(p, with, true), b = one_cluster(p, without, true);
  EXPECT_TRUE(has_cluster_means(a));
  EXPECT_FALSE(has_cluster_means(b));
  const double e_with = squared_error(p, a), e_without = squared_error(p, b);
  EXPECT_LT(e_with, 0.5 * e_without) << "with the mean " << e_with << ", without " << e_without; // 3.6x measured
}

// The mean is kept only where it measures better than the paper's codec: the encoding with
// cluster means is never worse than without, and where the mean is not kept it is the paper's
// codec bit for bit.
TEST(Ceob, ClusterMeansAreKeptOnlyWhereTheyMeasureBetter) {
  int kept = 0, not_kept = 0;
  struct Case {
    HrdfPlane plane;
    bool fp16;
    std::uint32_t t;
  };
  for (const Case& c : {Case{near_constant_plane(40), true, 8}, Case{near_constant_plane(40), false, 2},
                        Case{lobe_plane(40, kM1, kM2, 32), false, 8}, Case{spike_plane(40), false, 8}}) {
    CodecParams with = small_params(), without = small_params();
    with.t = without.t = c.t;
    with.storage_fp16 = without.storage_fp16 = c.fp16;
    without.cluster_means = false;
    const EncodedPlane a = one_cluster(c.plane, with, c.fp16), b = one_cluster(c.plane, without, c.fp16);
    const double e_with = squared_error(c.plane, a), e_without = squared_error(c.plane, b);
    EXPECT_LE(e_with, e_without * (1.0 + 1e-3)) << "t " << c.t << (c.fp16 ? " fp16" : "");
    if (has_cluster_means(a)) {
      EXPECT_LT(e_with, e_without) << "a mean kept where it does not help";
      ++kept;
      continue;
    }
    ++not_kept;
    EXPECT_EQ(a.dictionary, b.dictionary);
    EXPECT_EQ(a.coefficients, b.coefficients);
  }
  EXPECT_GT(kept, 0) << "no dataset kept its mean: the test says nothing";
  EXPECT_GT(not_kept, 0) << "every dataset kept its mean: the test says nothing";
}

// The preview is the paper's start, without the means' comparison (two or three encodings of
// the cluster, a fifth of a preview's time): even where training keeps a mean.
TEST(Ceob, ThePreviewIsThePlainStart) {
  const HrdfPlane p = near_constant_plane(32);
  CodecParams params = small_params();
  params.storage_fp16 = true;
  CeobTrace trained, preview;
  train_ceob(as_set(p), params, 4, &trained, false, /*memo=*/false);
  ASSERT_TRUE(trained.mean_kept) << "training kept no mean here: the test says nothing";
  params.anneal = false;
  const TrainedDictionary v = train_ceob(as_set(p), params, 4, &preview);
  EXPECT_FALSE(preview.mean_kept);
  params.cluster_means = false;
  EXPECT_EQ(train_ceob(as_set(p), params, 4).values, v.values);
}

TEST(Ceob, FreeEnergyNeverIncreasesWithinATemperature) {
  const HrdfPlane p = lobe_plane(24, kM1, kM2, 2);
  CeobTrace trace;
  train_ceob(as_set(p), small_params(), 3, &trace, /*record=*/true);
  ASSERT_GT(trace.free_energy.size(), 8u);
  int checked = 0;
  for (std::size_t j = 1; j < trace.free_energy.size(); ++j) {
    if (trace.level[j] != trace.level[j - 1]) continue; // beta changed: F is a different function
    EXPECT_LE(trace.free_energy[j], trace.free_energy[j - 1] * (1.0 + 1e-9) + 1e-12)
        << "step " << j << " at level " << trace.level[j];
    ++checked;
  }
  EXPECT_GT(checked, 8);
}

TEST(Ceob, TrainingEndsWithBinaryMemberships) {
  const HrdfPlane p = lobe_plane(32, kM1, kM2, 3);
  CeobTrace trace;
  train_ceob(as_set(p), small_params(), 4, &trace);
  EXPECT_LT(trace.binariness, small_params().membership_tolerance);
  EXPECT_TRUE(trace.converged);
  EXPECT_EQ(trace.training_size, 16u); // 50% of 32
}

// The refinement after annealing (ceob.cpp, refine) runs on the whole cluster, where annealing
// saw half of it: the cluster's error falls, and the error it reports bounds what the trained
// pairs give the cluster's HRDFs when they are encoded.
TEST(Ceob, RefinementLowersTheWholeClustersErrorAndReportsIt) {
  const HrdfPlane p = lobe_plane(40, kM1, kM2, 6);
  CodecParams params = small_params();
  params.cluster_means = false; // the pairs encode the HRDFs as they are
  params.storage_fp16 = false;
  CeobTrace trace;
  const TrainedDictionary d = train_ceob(as_set(p), params, 2, &trace, false, /*memo=*/false);
  EXPECT_EQ(trace.training_size, 20u);
  ASSERT_GT(trace.refine_sweeps, 0);
  EXPECT_LT(trace.refine_after, 0.9 * trace.refine_before);
  ASSERT_FALSE(trace.kept_start);
  double error = 0.0;
  for (std::size_t i = 0; i < p.n; ++i) {
    const HrdfCode code = ceob_codec().encode(d.values, p.hrdf(i), params, kM1, kM2);
    double total = 0.0, kept = 0.0;
    for (float v : p.hrdf(i)) total += static_cast<double>(v) * v;
    for (const Coefficient& c : code.coefficients) kept += static_cast<double>(kM1 * kM2) * c.value * c.value; // Parseval
    error += total - kept;
  }
  EXPECT_LE(error, trace.refine_after * (1.0 + 1e-4));
  EXPECT_GT(error, 0.0);
}

TEST(Ceob, ParsevalDroppedEnergyIsTheReconstructionError) {
  const HrdfPlane p = lobe_plane(30, kM1, kM2, 4);
  const CodecParams params = small_params();
  const std::vector<std::uint32_t> zeros(p.n, 0);
  const EncodedPlane e = encode_plane(p, zeros, ceob_codec(), params, {.round_to_fp16 = false});
  std::vector<float> rec(p.hrdf_size());
  const float* mean = e.cluster_dictionary(0); // the pair encodes H - mu (zero where none is kept)
  for (std::size_t i = 0; i < p.n; ++i) {
    double total = 0.0, kept = 0.0, error = 0.0;
    for (std::size_t a = 0; a < p.hrdf_size(); ++a) total += std::pow(static_cast<double>(p.hrdf(i)[a]) - mean[a], 2);
    // Stored coefficients are S / sqrt(m1 m2) (the storage scale): each carries m times its square.
    for (std::uint64_t j = e.coefficient_offset[i]; j < e.coefficient_offset[i + 1]; ++j)
      kept += static_cast<double>(kM1 * kM2) * e.coefficients[j].value * e.coefficients[j].value;
    decode_hrdf(e, i, rec);
    for (std::size_t a = 0; a < rec.size(); ++a) error += std::pow(static_cast<double>(p.hrdf(i)[a]) - rec[a], 2);
    EXPECT_NEAR(error, total - kept, 1e-4 * total) << "HRDF " << i;
  }
}

TEST(Ceob, CoefficientsComeInDescendingMagnitude) {
  const HrdfPlane p = lobe_plane(20, kM1, kM2, 5);
  const std::vector<std::uint32_t> zeros(p.n, 0);
  const EncodedPlane e = encode_plane(p, zeros, ceob_codec(), small_params());
  for (std::size_t i = 0; i < p.n; ++i) {
    EXPECT_EQ(e.coefficient_count(i), small_params().t);
    for (std::uint64_t j = e.coefficient_offset[i] + 1; j < e.coefficient_offset[i + 1]; ++j)
      EXPECT_GE(std::abs(e.coefficients[j - 1].value), std::abs(e.coefficients[j].value));
  }
}

// epsilon is a guarantee at float and at fp16 storage precision (where the rounded exemplars
// are no longer exactly orthogonal and Parseval alone would under-count the error).
class CeobEpsilon : public ::testing::TestWithParam<bool> {};

TEST_P(CeobEpsilon, IsRespectedForEveryHrdf) {
  const bool fp16 = GetParam();
  const HrdfPlane p = lobe_plane(40, kM1, kM2, 6);
  const std::vector<std::uint32_t> zeros(p.n, 0);
  for (double epsilon : {0.0005, 0.002, 0.01, 0.05}) {
    CodecParams params = small_params();
    params.epsilon = epsilon;
    params.t = kM1 * kM2; // no cap: every HRDF must reach the threshold
    const EncodedPlane e = encode_plane(p, zeros, ceob_codec(), params, {.round_to_fp16 = fp16});
    std::vector<float> rec(p.hrdf_size());
    std::size_t total_coefficients = 0;
    for (std::size_t i = 0; i < p.n; ++i) {
      decode_hrdf(e, i, rec);
      double sse = 0.0;
      for (std::size_t a = 0; a < rec.size(); ++a) sse += std::pow(static_cast<double>(p.hrdf(i)[a]) - rec[a], 2);
      const double rmse = std::sqrt(sse / static_cast<double>(rec.size()));
      EXPECT_LE(rmse, epsilon * params.peak * (1.0 + 1e-4)) << "HRDF " << i << " at epsilon " << epsilon;
      total_coefficients += e.coefficient_count(i);
    }
    // A looser threshold must actually save coefficients.
    EXPECT_LT(total_coefficients, p.n * p.hrdf_size());
  }
  // With a cap t, an HRDF either meets epsilon or uses exactly t coefficients.
  CodecParams capped = small_params();
  capped.epsilon = 0.002;
  const EncodedPlane e = encode_plane(p, zeros, ceob_codec(), capped, {.round_to_fp16 = fp16});
  std::vector<float> rec(p.hrdf_size());
  for (std::size_t i = 0; i < p.n; ++i) {
    decode_hrdf(e, i, rec);
    double sse = 0.0;
    for (std::size_t a = 0; a < rec.size(); ++a) sse += std::pow(static_cast<double>(p.hrdf(i)[a]) - rec[a], 2);
    const bool met = std::sqrt(sse / rec.size()) <= capped.epsilon * capped.peak * (1.0 + 1e-4);
    EXPECT_TRUE(met || e.coefficient_count(i) == capped.t) << "HRDF " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Precision, CeobEpsilon, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? std::string("fp16") : std::string("float"); });

TEST(Ceob, PicksTheSparsestExemplar) {
  // An HRDF that is exactly 2-sparse in exemplar 1 of a hand-made dictionary (exemplar 0 is a
  // rotation that spreads it), so the testing phase must choose exemplar 1 with 2 coefficients.
  const int m1 = 4, m2 = 4;
  std::vector<float> dict(16, 0.0f); // a zero mean, then the pairs
  Eigen::MatrixXd rot = Eigen::MatrixXd::Identity(4, 4);
  const double c = std::cos(0.7), s = std::sin(0.7);
  rot.block<2, 2>(0, 0) << c, -s, s, c;
  rot.block<2, 2>(2, 2) << c, s, -s, c;
  // At the storage scale (codec.h): sqrt(m1) U and sqrt(m2) V, so coefficients are S / sqrt(m1 m2).
  for (const Eigen::MatrixXd* u : std::initializer_list<const Eigen::MatrixXd*>{&rot, nullptr}) {
    const Eigen::MatrixXd m = u ? *u : Eigen::MatrixXd::Identity(4, 4);
    for (int pass = 0; pass < 2; ++pass) // U then V
      for (int r = 0; r < 4; ++r)
        for (int q = 0; q < 4; ++q) dict.push_back(2.0f * static_cast<float>(m(r, q)));
  }
  std::vector<float> h(16, 0.0f);
  h[1 * 4 + 2] = 5.0f;
  h[3 * 4 + 0] = -2.0f;
  const CodecParams params{.k = 2, .t = 8, .epsilon = 1e-6, .peak = 5.0};
  const HrdfCode code = ceob_codec().encode(dict, h, params, m1, m2);
  EXPECT_EQ(code.exemplar, 1);
  ASSERT_EQ(code.coefficients.size(), 2u);
  EXPECT_EQ(code.coefficients[0].index, ceob_index(1, 2));
  EXPECT_FLOAT_EQ(code.coefficients[0].value, 5.0f / 4.0f);
}

TEST(Ceob, DeterministicForAnyThreadCount) {
  const HrdfPlane p = lobe_plane(60, kM1, kM2, 7);
  std::vector<std::uint32_t> ids(p.n);
  for (std::size_t i = 0; i < p.n; ++i) ids[i] = static_cast<std::uint32_t>(i % 3);
  const EncodedPlane one = encode_plane(p, ids, ceob_codec(), small_params(), {.seed = 5, .threads = 1});
  const EncodedPlane two = encode_plane(p, ids, ceob_codec(), small_params(), {.seed = 5, .threads = 2});
  EXPECT_EQ(one.dictionary, two.dictionary);
  EXPECT_EQ(one.coefficients, two.coefficients);
  EXPECT_EQ(one.exemplar_of, two.exemplar_of);
  const EncodedPlane other = encode_plane(p, ids, ceob_codec(), small_params(), {.seed = 6, .threads = 2});
  EXPECT_NE(one.dictionary, other.dictionary);
}

// Rank-1 HRDFs (an emitter's near-constant field, or any separable one): H_i = c_i a b^T with
// dense a, b. Exemplars that start from the singular bases of training HRDFs represent them
// with one coefficient; from random orthogonal starts (measured) training stays at a dense
// fixed point where the leading coefficient leaves 58 % of the energy.
TEST(Ceob, RankOneHrdfsNeedOneCoefficient) {
  HrdfPlane p(40, kM1, kM2);
  for (std::size_t i = 0; i < p.n; ++i)
    for (int r = 0; r < kM1; ++r)
      for (int c = 0; c < kM2; ++c)
        p.values[(i * kM1 + r) * kM2 + c] =
            static_cast<float>((1.0 + 0.1 * static_cast<double>(i)) * (2.0 + std::sin(0.3 * r)) * (1.0 + 0.5 * std::cos(0.7 * c)));
  const std::vector<std::uint32_t> ids(p.n, 0);
  const EncodedPlane e = encode_plane(p, ids, ceob_codec(), small_params(), {.round_to_fp16 = false});
  double energy = 0.0;
  for (float v : p.values) energy += double(v) * v;
  // Trained with t = 8, the leading coefficient alone (LOD level 3) already holds it all.
  EXPECT_LT(compare_encoded(p, truncate_to_lod(e, 1), 1.0).sum_squared_error, 1e-8 * energy);
}

TEST(Ceob, AllBlackClusterEncodesToNothing) {
  const HrdfPlane p(8, kM1, kM2);
  const std::vector<std::uint32_t> zeros(p.n, 0);
  const EncodedPlane e = encode_plane(p, zeros, ceob_codec(), small_params());
  EXPECT_EQ(e.coefficients.size(), 0u);
  EXPECT_EQ(compare_encoded(p, e, 1.0).sum_squared_error, 0.0);
}

TEST(Ceob, RejectsBadParametersByName) {
  const auto message = [](CodecParams p) {
    try {
      ceob_codec().check(p, kM1, kM2);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CodecParams p = small_params();
  p.t = 0;
  EXPECT_NE(message(p).find("t = 0"), std::string::npos);
  p.t = kM1 * kM2 + 1;
  EXPECT_NE(message(p).find("t = 129"), std::string::npos);
  p = small_params();
  p.k = 0;
  EXPECT_NE(message(p).find("k = 0"), std::string::npos);
  p = small_params();
  p.epsilon = -1;
  EXPECT_NE(message(p).find("epsilon"), std::string::npos);
  p = small_params();
  p.train_fraction = 0;
  EXPECT_NE(message(p).find("fraction"), std::string::npos);
  EXPECT_EQ(message(small_params()), "");
}

} // namespace
} // namespace slf::cook
