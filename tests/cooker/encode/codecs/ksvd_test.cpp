// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/encode/codecs/ksvd.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "slf/cook/common/random.h"
#include "slf/decode/decode.h"

namespace slf::cook {
namespace {

// A random m x k dictionary (row-major D(alpha, atom)) of unit-norm Gaussian atoms.
std::vector<float> random_dictionary(int m, int k, Rng& rng) {
  std::vector<double> d(static_cast<std::size_t>(m) * k);
  for (double& v : d) v = rng.normal();
  std::vector<float> out(d.size());
  for (int a = 0; a < k; ++a) {
    double norm = 0.0;
    for (int r = 0; r < m; ++r) norm += d[r * k + a] * d[r * k + a];
    for (int r = 0; r < m; ++r) out[r * k + a] = static_cast<float>(d[r * k + a] / std::sqrt(norm));
  }
  return out;
}

// n HRDFs, each a combination of `t` distinct atoms of `d` with coefficients of magnitude in
// [1, 2] and random signs, plus Gaussian noise of standard deviation `noise`.
std::vector<float> sparse_data(const std::vector<float>& d, int m, int k, int n, int t, double noise, Rng& rng) {
  std::vector<float> y(static_cast<std::size_t>(m) * n, 0.0f);
  for (int i = 0; i < n; ++i) {
    std::vector<int> atoms;
    while (static_cast<int>(atoms.size()) < t) {
      const int a = static_cast<int>(rng.below(static_cast<std::uint64_t>(k)));
      if (std::find(atoms.begin(), atoms.end(), a) == atoms.end()) atoms.push_back(a);
    }
    for (int a : atoms) {
      const double c = (1.0 + rng.uniform()) * (rng.uniform() < 0.5 ? -1.0 : 1.0);
      for (int r = 0; r < m; ++r) y[i * m + r] += static_cast<float>(c * d[r * k + a]);
    }
    for (int r = 0; r < m; ++r) y[i * m + r] += static_cast<float>(noise * rng.normal());
  }
  return y;
}

// n HRDF-like m1 x m2 images: a diffuse floor plus 1 to 3 Gaussian lobes of random centre,
// width and height (the structure glossy HRDFs have).
std::vector<float> lobe_data(int m1, int m2, int n, Rng& rng) {
  std::vector<float> y(static_cast<std::size_t>(m1) * m2 * n);
  for (int i = 0; i < n; ++i) {
    const double floor = 0.1 + 0.2 * rng.uniform();
    const int lobes = 1 + static_cast<int>(rng.below(3));
    double cr[3], cc[3], width[3], height[3];
    for (int l = 0; l < lobes; ++l) {
      cr[l] = rng.uniform() * m1;
      cc[l] = rng.uniform() * m2;
      width[l] = 0.8 + 2.5 * rng.uniform();
      height[l] = 0.5 + 4.0 * rng.uniform();
    }
    for (int r = 0; r < m1; ++r)
      for (int c = 0; c < m2; ++c) {
        double v = floor;
        for (int l = 0; l < lobes; ++l) {
          const double dr = r + 0.5 - cr[l], dc = c + 0.5 - cc[l];
          v += height[l] * std::exp(-(dr * dr + dc * dc) / (2.0 * width[l] * width[l]));
        }
        y[(static_cast<std::size_t>(i) * m1 + r) * m2 + c] = static_cast<float>(v);
      }
  }
  return y;
}

HrdfSet make_set(const std::vector<float>& values, int m1, int m2) {
  HrdfSet s;
  s.values = values;
  s.m1 = m1;
  s.m2 = m2;
  return s;
}

// D x in double, straight from the definition.
std::vector<double> reconstruct(const std::vector<float>& d, int k, const HrdfCode& code, int m) {
  std::vector<double> out(static_cast<std::size_t>(m), 0.0);
  for (const Coefficient& c : code.coefficients)
    for (int r = 0; r < m; ++r) out[r] += static_cast<double>(c.value) * d[r * k + c.index];
  return out;
}

double squared_error(std::span<const float> y, const std::vector<double>& x) {
  double e = 0.0;
  for (std::size_t r = 0; r < y.size(); ++r) e += (y[r] - x[r]) * (y[r] - x[r]);
  return e;
}

double squared_norm(std::span<const float> y) {
  double e = 0.0;
  for (float v : y) e += static_cast<double>(v) * v;
  return e;
}

// Relative RMS error of encoding every HRDF of `set` with `d`.
double relative_encoding_error(const HrdfSet& set, const std::vector<float>& d, int k, int t) {
  double err = 0.0, norm = 0.0;
  const int m = static_cast<int>(set.hrdf_size());
  for (std::size_t i = 0; i < set.count(); ++i) {
    const HrdfCode code = omp_encode(d, static_cast<std::uint32_t>(k), set.hrdf(i), static_cast<std::uint32_t>(t));
    err += squared_error(set.hrdf(i), reconstruct(d, k, code, m));
    norm += squared_norm(set.hrdf(i));
  }
  return std::sqrt(err / norm);
}

// Unit atoms at the storage scale (codec.h): norm sqrt(m).
void expect_storage_norm_atoms(const std::vector<float>& d, int m, int k) {
  ASSERT_EQ(d.size(), static_cast<std::size_t>(m) * k);
  for (int a = 0; a < k; ++a) {
    double norm = 0.0;
    for (int r = 0; r < m; ++r) norm += static_cast<double>(d[r * k + a]) * d[r * k + a];
    EXPECT_NEAR(std::sqrt(norm / m), 1.0, 1e-5) << "atom " << a;
  }
}

void expect_non_increasing(const KsvdTrace& trace) {
  for (std::size_t j = 1; j < trace.error_per_iteration.size(); ++j)
    EXPECT_LE(trace.error_per_iteration[j], trace.error_per_iteration[j - 1]) << "iteration " << j;
}

CodecParams ksvd_params(std::uint32_t k, std::uint32_t t, std::uint32_t iterations) {
  CodecParams p;
  p.k = k;
  p.t = t;
  p.ksvd_iterations = iterations;
  return p;
}

std::string check_message(const CodecParams& p, int m1, int m2) {
  try {
    ksvd_codec().check(p, m1, m2);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

TEST(KsvdTraining, ErrorNeverIncreasesOnNoisySparseData) {
  Rng rng(11);
  const int m1 = 8, m2 = 8, m = 64, k = 16, n = 200, t = 3;
  const std::vector<float> hidden = random_dictionary(m, k, rng);
  const std::vector<float> values = sparse_data(hidden, m, k, n, t, 0.02, rng);
  KsvdTrace trace;
  const std::vector<float> d = train_ksvd(make_set(values, m1, m2), ksvd_params(k, t, 20), 5, &trace).values;
  // At least 10 iterations (ksvd.cpp, kMinIterations), then it stops where an iteration gained
  // less than 1e-3 of the error, or at the cap of 20.
  const std::vector<double>& e = trace.error_per_iteration;
  ASSERT_GE(e.size(), 10u);
  ASSERT_LE(e.size(), 20u);
  EXPECT_EQ(trace.converged, e.size() < 20u || e[18] - e[19] <= 1e-3 * e[18]);
  if (trace.converged) {
    EXPECT_LE(e[e.size() - 2] - e.back(), 1e-3 * e[e.size() - 2]);
  }
  for (std::size_t j = 9; j + 1 < e.size(); ++j) EXPECT_GT(e[j - 1] - e[j], 1e-3 * e[j - 1]) << "iteration " << j + 1;
  expect_non_increasing(trace);
  // It learns something, too: well below the first iteration's error.
  EXPECT_LT(trace.error_per_iteration.back(), 0.25 * trace.error_per_iteration.front());
  expect_storage_norm_atoms(d, m, k);
}

TEST(KsvdTraining, ErrorNeverIncreasesOnLobes) {
  Rng rng(12);
  const int m1 = 8, m2 = 4, m = 32, k = 16, n = 80;
  const std::vector<float> values = lobe_data(m1, m2, n, rng);
  for (std::uint32_t t : {1u, 3u, 8u}) {
    KsvdTrace trace;
    const std::vector<float> d = train_ksvd(make_set(values, m1, m2), ksvd_params(k, t, 12), 3, &trace).values;
    ASSERT_GE(trace.error_per_iteration.size(), 10u); // never stops before the tenth
    ASSERT_LE(trace.error_per_iteration.size(), 12u);
    expect_non_increasing(trace);
    EXPECT_LT(trace.error_per_iteration.back(), trace.error_per_iteration.front()) << "t = " << t;
    expect_storage_norm_atoms(d, m, k);
  }
}

// The returned dictionary is the iteration's that plain OMP (the encoding) codes the cluster
// best with: encoding the cluster with what train_ksvd returns gives the error the trace
// records for that iteration, and no iteration's recorded error is lower.
TEST(KsvdTraining, KeepsTheDictionaryThatEncodesBest) {
  Rng rng(13);
  const int m1 = 8, m2 = 4, k = 16, n = 80, t = 3;
  const std::vector<float> values = lobe_data(m1, m2, n, rng);
  const HrdfSet set = make_set(values, m1, m2);
  KsvdTrace trace;
  const std::vector<float> d = train_ksvd(set, ksvd_params(k, t, 30), 3, &trace).values;
  const std::vector<double>& encoding = trace.encoding_error_per_iteration;
  ASSERT_EQ(encoding.size(), trace.error_per_iteration.size());
  ASSERT_GE(trace.best_iteration, 1u); // training improved on the initial dictionary
  ASSERT_LE(trace.best_iteration, encoding.size());
  const double chosen = encoding[trace.best_iteration - 1];
  for (double e : encoding) EXPECT_GE(e, chosen);
  double energy = 0.0;
  for (float v : values) energy += static_cast<double>(v) * v;
  const double stored = relative_encoding_error(set, d, k, t); // float atoms at the storage scale
  EXPECT_NEAR(stored * stored * energy, chosen, 1e-4 * energy);
}

TEST(KsvdTraining, ReconstructsExactlySparseData) {
  // Aharon et al. 2006, Section V, in small: signals exactly t-sparse in a hidden dictionary.
  // Plain K-SVD gets stuck here on some seeds (one atom straddling two hidden ones); the atom
  // swap gets it out.
  Rng rng(21);
  const int m1 = 8, m2 = 8, m = 64, k = 16, n = 500, t = 3;
  const std::vector<float> hidden = random_dictionary(m, k, rng);
  const std::vector<float> values = sparse_data(hidden, m, k, n, t, 0.0, rng);
  const HrdfSet set = make_set(values, m1, m2);
  KsvdTrace trace;
  const std::vector<float> d = train_ksvd(set, ksvd_params(k, t, 50), 1, &trace).values;
  expect_non_increasing(trace);
  EXPECT_LT(relative_encoding_error(set, d, k, t), 1e-2);
  // The trace agrees: the training error is small relative to ||Y||^2.
  double energy = 0.0;
  for (float v : values) energy += static_cast<double>(v) * v;
  EXPECT_LT(std::sqrt(trace.error_per_iteration.back() / energy), 1e-2);
}

TEST(KsvdTraining, AtomsHaveTheStorageNormInEveryRegime) {
  Rng rng(31);
  const int m1 = 4, m2 = 4, m = 16;
  const std::vector<float> lobes = lobe_data(m1, m2, 40, rng);
  expect_storage_norm_atoms(train_ksvd(make_set(lobes, m1, m2), ksvd_params(10, 2, 5), 1).values, m, 10);
  expect_storage_norm_atoms(train_ksvd(make_set(lobes, m1, m2), ksvd_params(10, 2, 0), 1).values, m, 10); // initialisation
  // Fewer HRDFs than atoms, and all-zero HRDFs: random and re-seeded atoms.
  const std::vector<float> few(lobes.begin(), lobes.begin() + 3 * m);
  expect_storage_norm_atoms(train_ksvd(make_set(few, m1, m2), ksvd_params(10, 2, 5), 1).values, m, 10);
  const std::vector<float> zeros(5 * m, 0.0f);
  KsvdTrace trace;
  expect_storage_norm_atoms(train_ksvd(make_set(zeros, m1, m2), ksvd_params(6, 2, 3), 1, &trace).values, m, 6);
  EXPECT_EQ(trace.replaced_atoms, 6u); // nothing is used; nothing to gain: one iteration
  EXPECT_EQ(trace.error_per_iteration.size(), 1u);
  EXPECT_TRUE(trace.converged);
  EXPECT_EQ(trace.error_per_iteration.back(), 0.0);
}

TEST(KsvdTraining, ClusterSmallerThanDictionaryIsRepresentedExactly) {
  // With n < K every HRDF starts as an atom of its own, so one atom each represents it.
  Rng rng(41);
  const int m1 = 4, m2 = 4, k = 12, n = 5;
  const std::vector<float> values = lobe_data(m1, m2, n, rng);
  const HrdfSet set = make_set(values, m1, m2);
  KsvdTrace trace;
  const std::vector<float> d = train_ksvd(set, ksvd_params(k, 2, 4), 9, &trace).values;
  expect_non_increasing(trace);
  EXPECT_GT(trace.replaced_atoms, 0u); // the k - n spare atoms are unused and re-seeded
  EXPECT_LT(relative_encoding_error(set, d, k, 2), 1e-5);
}

TEST(KsvdTraining, DeterministicInSeed) {
  Rng rng(51);
  const int m1 = 8, m2 = 4, k = 16, n = 60, t = 4;
  const std::vector<float> values = lobe_data(m1, m2, n, rng);
  const HrdfSet set = make_set(values, m1, m2);
  const CodecParams p = ksvd_params(k, t, 6);
  KsvdTrace trace_a, trace_b;
  const std::vector<float> a = train_ksvd(set, p, 77, &trace_a).values;
  // The same data at another address: results must not depend on memory alignment.
  std::vector<float> shifted(values.size() + 1);
  std::copy(values.begin(), values.end(), shifted.begin() + 1);
  const std::vector<float> b =
      train_ksvd(make_set(std::vector<float>(shifted.begin() + 1, shifted.end()), m1, m2), p, 77, &trace_b).values;
  HrdfSet offset_set = set;
  offset_set.values = std::span<const float>(shifted).subspan(1);
  const std::vector<float> b2 = train_ksvd(offset_set, p, 77).values;
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, b2);
  EXPECT_EQ(trace_a.error_per_iteration, trace_b.error_per_iteration);
  for (std::size_t i = 0; i < set.count(); ++i)
    EXPECT_EQ(ksvd_codec().encode(a, set.hrdf(i), p, m1, m2).coefficients,
              ksvd_codec().encode(b, set.hrdf(i), p, m1, m2).coefficients);
  EXPECT_NE(a, train_ksvd(set, p, 78).values);
  EXPECT_EQ(ksvd_codec().train(set, p, 77).values, a); // the codec is train_ksvd
}

TEST(KsvdTraining, RejectsMalformedInput) {
  const std::vector<float> values(10, 1.0f);
  EXPECT_THROW(train_ksvd(make_set(values, 2, 2), ksvd_params(2, 1, 1), 1), std::invalid_argument);
  EXPECT_THROW(train_ksvd(make_set({}, 2, 2), ksvd_params(2, 1, 1), 1), std::invalid_argument);
  EXPECT_THROW(train_ksvd(make_set(values, 1, 10), ksvd_params(2, 3, 1), 1), std::invalid_argument); // t > k
}

TEST(KsvdOmp, RecoversExactSparseCode) {
  Rng rng(61);
  const int m = 128, k = 40;
  const std::vector<float> d = random_dictionary(m, k, rng);
  const std::uint32_t atoms[3] = {7, 22, 31};
  const float coefficients[3] = {-1.0f, 3.0f, 2.0f};
  std::vector<float> y(m, 0.0f);
  for (int j = 0; j < 3; ++j)
    for (int r = 0; r < m; ++r) y[r] += coefficients[j] * d[r * k + atoms[j]];
  const HrdfCode code = omp_encode(d, k, y, 6);
  ASSERT_EQ(code.coefficients.size(), 3u); // stops early: the residual is zero
  EXPECT_EQ(code.coefficients[0].index, 22u);
  EXPECT_EQ(code.coefficients[1].index, 31u);
  EXPECT_EQ(code.coefficients[2].index, 7u);
  EXPECT_NEAR(code.coefficients[0].value, 3.0f, 1e-5);
  EXPECT_NEAR(code.coefficients[1].value, 2.0f, 1e-5);
  EXPECT_NEAR(code.coefficients[2].value, -1.0f, 1e-5);
  EXPECT_LT(squared_error(y, reconstruct(d, k, code, m)), 1e-10 * squared_norm(y));
  EXPECT_EQ(code.exemplar, 0u);
}

TEST(KsvdOmp, KeepsAtMostTSortedByMagnitude) {
  Rng rng(62);
  const int m = 48, k = 30;
  const std::vector<float> d = random_dictionary(m, k, rng);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<float> y(m);
    for (float& v : y) v = static_cast<float>(rng.normal());
    for (std::uint32_t t : {1u, 4u, 9u}) {
      const HrdfCode code = omp_encode(d, k, y, t);
      ASSERT_EQ(code.coefficients.size(), t); // generic y: no early stop
      for (std::size_t j = 1; j < code.coefficients.size(); ++j) {
        const float prev = std::abs(code.coefficients[j - 1].value), cur = std::abs(code.coefficients[j].value);
        EXPECT_TRUE(prev > cur || (prev == cur && code.coefficients[j - 1].index < code.coefficients[j].index));
      }
      for (std::size_t j = 0; j < code.coefficients.size(); ++j)
        for (std::size_t l = 0; l < j; ++l) EXPECT_NE(code.coefficients[j].index, code.coefficients[l].index);
      // The least-squares fit on its support: the residual is orthogonal to the chosen atoms.
      const std::vector<double> x = reconstruct(d, k, code, m);
      for (const Coefficient& c : code.coefficients) {
        double dot = 0.0;
        for (int r = 0; r < m; ++r) dot += (y[r] - x[r]) * d[r * k + c.index];
        EXPECT_NEAR(dot, 0.0, 1e-4);
      }
    }
  }
}

TEST(KsvdOmp, OrthonormalDictionaryPicksLargestEntries) {
  const int m = 6;
  std::vector<float> identity(m * m, 0.0f);
  for (int r = 0; r < m; ++r) identity[r * m + r] = 1.0f;
  const std::vector<float> y = {0.5f, -4.0f, 0.0f, 2.0f, -2.0f, 1.0f};
  const HrdfCode code = omp_encode(identity, m, y, 3);
  ASSERT_EQ(code.coefficients.size(), 3u);
  EXPECT_EQ(code.coefficients[0], (Coefficient{1, -4.0f}));
  EXPECT_EQ(code.coefficients[1], (Coefficient{3, 2.0f})); // ties by atom id
  EXPECT_EQ(code.coefficients[2], (Coefficient{4, -2.0f}));
}

TEST(KsvdOmp, DegenerateInputs) {
  Rng rng(63);
  const int m = 16, k = 8;
  std::vector<float> d = random_dictionary(m, k, rng);
  EXPECT_TRUE(omp_encode(d, k, std::vector<float>(m, 0.0f), 4).coefficients.empty());
  // Atom 1 duplicates atom 0: never both chosen, and the code stays finite.
  for (int r = 0; r < m; ++r) d[r * k + 1] = d[r * k + 0];
  std::vector<float> y(m);
  for (int r = 0; r < m; ++r) y[r] = 2.0f * d[r * k + 0] + 0.5f * d[r * k + 5];
  const HrdfCode code = omp_encode(d, k, y, 4);
  ASSERT_EQ(code.coefficients.size(), 2u);
  EXPECT_NEAR(code.coefficients[0].value, 2.0f, 1e-5);
  EXPECT_EQ(code.coefficients[1].index, 5u);
  EXPECT_THROW(omp_encode(d, k + 1, y, 4), std::invalid_argument);
  EXPECT_THROW(ksvd_codec().encode(d, y, ksvd_params(k, 2, 1), 4, 5), std::invalid_argument);
}

TEST(KsvdCodec, Identity) {
  EXPECT_EQ(ksvd_codec().method(), Method::ksvd);
  EXPECT_EQ(ksvd_codec().name(), "ksvd");
  EXPECT_TRUE(ksvd_codec().uses_clusters());
  EXPECT_EQ(ksvd_codec().atoms(ksvd_params(64, 16, 10)), 64u);
}

TEST(KsvdCodec, CheckRejectsBadParameters) {
  EXPECT_EQ(check_message(ksvd_params(64, 16, 10), 32, 16), "");
  EXPECT_EQ(check_message(ksvd_params(65535, 512, 10), 32, 16), "");
  EXPECT_EQ(check_message(ksvd_params(8, 8, 0), 4, 2), "");

  const std::string k0 = check_message(ksvd_params(0, 1, 10), 32, 16);
  EXPECT_NE(k0.find("k (dictionary atoms) = 0"), std::string::npos) << k0;
  EXPECT_NE(k0.find("[1, 65535]"), std::string::npos) << k0;
  const std::string k_big = check_message(ksvd_params(65536, 1, 10), 32, 16);
  EXPECT_NE(k_big.find("k (dictionary atoms) = 65536"), std::string::npos) << k_big;

  const std::string t0 = check_message(ksvd_params(64, 0, 10), 32, 16);
  EXPECT_NE(t0.find("t (non-zero coefficients per HRDF) = 0"), std::string::npos) << t0;
  EXPECT_NE(t0.find("[1, 64]"), std::string::npos) << t0;
  const std::string t_over_k = check_message(ksvd_params(64, 65, 10), 32, 16);
  EXPECT_NE(t_over_k.find("t (non-zero coefficients per HRDF) = 65"), std::string::npos) << t_over_k;
  EXPECT_NE(t_over_k.find("t <= k = 64"), std::string::npos) << t_over_k;
  const std::string t_over_m = check_message(ksvd_params(64, 9, 10), 4, 2);
  EXPECT_NE(t_over_m.find("t (non-zero coefficients per HRDF) = 9"), std::string::npos) << t_over_m;
  EXPECT_NE(t_over_m.find("[1, 8]"), std::string::npos) << t_over_m;
  EXPECT_NE(t_over_m.find("m1*m2 = 8"), std::string::npos) << t_over_m;

  EXPECT_NE(check_message(ksvd_params(8, 2, 10), 0, 4).find("m1 x m2 = 0 x 4"), std::string::npos);
}

TEST(KsvdCodec, DecodeMatchesDictionaryTimesCode) {
  Rng rng(71);
  const int m1 = 4, m2 = 6, m = 24, k = 10, n = 30;
  const CodecParams p = ksvd_params(k, 3, 4);
  const std::vector<float> values = lobe_data(m1, m2, n, rng);
  const HrdfSet set = make_set(values, m1, m2);
  // Two clusters (even and odd HRDFs, each with its own dictionary) so offsets matter.
  const std::vector<float> d0 = ksvd_codec().train(set, p, 1).values;
  const std::vector<float> d1 = random_dictionary(m, k, rng);
  const std::vector<float>* dictionaries[2] = {&d0, &d1};

  EncodedPlane plane;
  plane.method = Method::ksvd;
  plane.m1 = m1;
  plane.m2 = m2;
  plane.atoms = k;
  plane.dictionary = d0;
  plane.dictionary.insert(plane.dictionary.end(), d1.begin(), d1.end());
  plane.dictionary_offset = {0, d0.size(), plane.dictionary.size()};
  plane.coefficient_offset = {0};
  std::vector<HrdfCode> codes;
  for (int i = 0; i < n; ++i) {
    plane.cluster_of.push_back(static_cast<std::uint32_t>(i % 2));
    codes.push_back(ksvd_codec().encode(*dictionaries[i % 2], set.hrdf(i), p, m1, m2));
    EXPECT_LE(codes.back().coefficients.size(), p.t);
    plane.coefficients.insert(plane.coefficients.end(), codes.back().coefficients.begin(),
                              codes.back().coefficients.end());
    plane.coefficient_offset.push_back(plane.coefficients.size());
  }
  ASSERT_EQ(validate(plane), "");
  std::vector<float> decoded(m);
  for (int i = 0; i < n; ++i) {
    decode_hrdf(plane, i, decoded);
    const std::vector<double> expected = reconstruct(*dictionaries[i % 2], k, codes[i], m);
    for (int r = 0; r < m; ++r) EXPECT_NEAR(decoded[r], expected[r], 1e-5 * (1.0 + std::abs(expected[r])));
    EXPECT_FLOAT_EQ(decode_sample(plane, i, 2, 5), decoded[2 * m2 + 5]);
  }
  // The trained cluster is represented well; the random one is not: the dictionaries differ.
  double err0 = 0.0, err1 = 0.0;
  for (int i = 0; i < n; ++i)
    (i % 2 ? err1 : err0) += squared_error(set.hrdf(i), reconstruct(*dictionaries[i % 2], k, codes[i], m));
  EXPECT_LT(err0, err1);
}

TEST(KsvdCodec, ByteCostAddsUp) {
  EncodedPlane plane;
  plane.method = Method::ksvd;
  plane.m1 = 4;
  plane.m2 = 2;
  plane.atoms = 16; // 4-bit atom ids
  plane.cluster_of = {0, 1, 1};
  plane.dictionary.assign(2 * 8 * 16, 0.125f);
  plane.dictionary_offset = {0, 8 * 16, 2 * 8 * 16};
  plane.coefficients = {{3, 1.0f}, {1, 0.5f}, {15, 2.0f}, {0, -1.0f}, {2, 0.25f}};
  plane.coefficient_offset = {0, 2, 2, 5};
  ASSERT_EQ(validate(plane), "");
  // Counts 2, 0, 3 at 2 bits (1 byte), cluster ids at 1 bit (1 byte), 2 clusters x 8 x 16
  // fp16 atom values, 5 fp16 values, 5 x 4 bits of ids = 3 bytes, and 4 LOD-table starts.
  EXPECT_EQ(ksvd_codec().byte_cost(plane), 1u + 1u + 2 * 2 * 8 * 16 + 2 * 5 + 3 + 4 * 8);
}

} // namespace
} // namespace slf::cook
