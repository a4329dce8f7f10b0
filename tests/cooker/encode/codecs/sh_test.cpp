// SPDX-License-Identifier: Apache-2.0
// Tests of the SH codec (codecs/sh.h): exact on band-limited data, least-squares optimal,
// nested in t where the fit has full rank, truncation bounded as documented, parameter
// checks, byte cost, and the thread-safe fit cache. Reconstructions go through the runtime's
// reference decoder (decode.h), so they test what the renderer will see.
#include "slf/cook/encode/codecs/sh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/SVD>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "slf/math/concentric_map.h"
#include "slf/cook/common/random.h"
#include "slf/decode/decode.h"
#include "slf/core/encoded_plane.h"
#include "slf/math/sh_basis.h"

namespace slf::cook {
namespace {

CodecParams params_with_t(std::uint32_t t) {
  CodecParams p;
  p.t = t;
  return p;
}

// An EncodedPlane as encode_plane would assemble it for SH: one cluster, no dictionary.
EncodedPlane make_plane(int m1, int m2, std::uint32_t t, const std::vector<HrdfCode>& codes) {
  EncodedPlane plane;
  plane.method = Method::sh;
  plane.m1 = m1;
  plane.m2 = m2;
  plane.atoms = t;
  plane.cluster_of.assign(codes.size(), 0);
  plane.dictionary_offset = {0, 0};
  plane.coefficient_offset.push_back(0);
  for (const HrdfCode& code : codes) {
    plane.coefficients.insert(plane.coefficients.end(), code.coefficients.begin(), code.coefficients.end());
    plane.coefficient_offset.push_back(plane.coefficients.size());
  }
  return plane;
}

std::vector<float> decode(const EncodedPlane& plane, std::size_t i) {
  std::vector<float> out(plane.hrdf_size());
  decode_hrdf(plane, i, out);
  return out;
}

// Encodes one HRDF and decodes it through the reference decoder.
std::vector<float> round_trip(const std::vector<float>& h, int m1, int m2, std::uint32_t t) {
  const HrdfCode code = sh_codec().encode({}, h, params_with_t(t), m1, m2);
  return decode(make_plane(m1, m2, t, {code}), 0);
}

// A glossy lobe around r: exp(-(1 - w.r) / s), peak 1, not band-limited.
std::vector<float> lobe(int m1, int m2, glm::dvec3 r, double s) {
  std::vector<float> h;
  for (int a = 0; a < m1; ++a)
    for (int b = 0; b < m2; ++b)
      h.push_back(static_cast<float>(std::exp(-(1.0 - glm::dot(glm::dvec3(cell_direction(m1, m2, a, b)), r)) / s)));
  return h;
}

double l2(const std::vector<float>& a, const std::vector<float>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
  return std::sqrt(sum);
}

Eigen::VectorXd to_eigen(const std::vector<float>& h) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(h.size()));
  for (std::size_t i = 0; i < h.size(); ++i) v(static_cast<Eigen::Index>(i)) = h[i];
  return v;
}

double largest_singular_value(const Eigen::MatrixXd& B) { return Eigen::JacobiSVD<Eigen::MatrixXd>(B).singularValues()(0); }

// Reflection directions: two generic ones and one 6 degrees above the horizon, where the
// hemisphere's missing half matters most.
std::vector<glm::dvec3> lobe_directions() {
  return {glm::normalize(glm::dvec3(0.5, -0.3, 0.8)), glm::normalize(glm::dvec3(-0.2, 0.7, 0.4)),
          glm::normalize(glm::dvec3(0.6, 0.8, 0.1))};
}

std::string check_message(std::uint32_t t, int m1, int m2) {
  try {
    sh_codec().check(params_with_t(t), m1, m2);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

TEST(ShCodec, Interface) {
  const Codec& codec = sh_codec();
  EXPECT_EQ(codec.method(), Method::sh);
  EXPECT_EQ(codec.name(), "sh");
  EXPECT_FALSE(codec.uses_clusters());
  for (const std::uint32_t t : {2u, 4u, 8u, 16u, 32u, 64u}) {
    EXPECT_EQ(codec.atoms(params_with_t(t)), t);
    EXPECT_EQ(dictionary_size(Method::sh, 32, 16, t), 0u);
  }
  const std::vector<float> values(3 * 32 * 16, 1.0f);
  EXPECT_TRUE(codec.train(HrdfSet{values, 32, 16}, params_with_t(16), 7).values.empty());
}

// (a) A series over the first t basis functions, sampled at the cell centres, is recovered
// exactly: coefficients and the decoded HRDF.
class ShCodecBandLimited : public testing::TestWithParam<std::tuple<std::pair<int, int>, std::uint32_t>> {};

TEST_P(ShCodecBandLimited, RecoversCoefficientsAndHrdf) {
  const auto [resolution, t] = GetParam();
  const auto [m1, m2] = resolution;
  ASSERT_EQ(sh_fit_rank(m1, m2, t), t) << "exactness needs a full-rank fit";
  const Eigen::MatrixXd B = sh_design_matrix(m1, m2, t);
  Rng rng(derive_seed(42, static_cast<std::uint64_t>(m1 * m2), t));
  std::vector<std::vector<float>> hrdfs;
  std::vector<std::vector<double>> truths;
  std::vector<HrdfCode> codes;
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd c(t);
    for (std::uint32_t j = 0; j < t; ++j) c(j) = rng.normal();
    const Eigen::VectorXd h = B * c;
    std::vector<float> hf(h.size());
    for (Eigen::Index i = 0; i < h.size(); ++i) hf[static_cast<std::size_t>(i)] = static_cast<float>(h(i));
    const HrdfCode code = sh_codec().encode({}, hf, params_with_t(t), m1, m2);
    ASSERT_EQ(code.coefficients.size(), t);
    const double scale = c.cwiseAbs().maxCoeff();
    for (std::uint32_t j = 0; j < t; ++j) {
      EXPECT_EQ(code.coefficients[j].index, j) << "band order";
      EXPECT_NEAR(code.coefficients[j].value, c(j), 1e-4 * scale) << "j = " << j;
    }
    hrdfs.push_back(hf);
    codes.push_back(code);
  }
  const EncodedPlane plane = make_plane(m1, m2, t, codes);
  ASSERT_EQ(validate(plane), "");
  for (std::size_t i = 0; i < hrdfs.size(); ++i) {
    const std::vector<float> got = decode(plane, i);
    float scale = 0.0f;
    for (const float v : hrdfs[i]) scale = std::max(scale, std::abs(v));
    for (std::size_t a = 0; a < got.size(); ++a) EXPECT_NEAR(got[a], hrdfs[i][a], 1e-4 * scale) << "cell " << a;
  }
}

std::string band_limited_name(const testing::TestParamInfo<ShCodecBandLimited::ParamType>& info) {
  const auto& [resolution, t] = info.param;
  return std::to_string(resolution.first) + "x" + std::to_string(resolution.second) + "_t" + std::to_string(t);
}

INSTANTIATE_TEST_SUITE_P(ShResolutions, ShCodecBandLimited,
                         testing::Combine(testing::Values(std::pair{32, 16}, std::pair{8, 8}),
                                          testing::Values(1u, 4u, 9u, 16u)),
                         band_limited_name);

// Where the fit drops directions (sh_rank_cutoff), a band-limited HRDF still decodes to
// within the dropped singular values: ||B c - h|| <= cutoff * sigma_max * ||c_true||.
TEST(ShCodec, TruncationLosesOnlyTheDroppedDirections) {
  for (const auto& [m1, m2, t] : {std::tuple{32, 16, 64u}, std::tuple{8, 8, 25u}, std::tuple{8, 8, 64u}}) {
    ASSERT_LT(sh_fit_rank(m1, m2, t), t) << m1 << "x" << m2 << " t = " << t << " was expected to truncate";
    const Eigen::MatrixXd B = sh_design_matrix(m1, m2, t);
    Rng rng(derive_seed(5, t));
    Eigen::VectorXd c(t);
    for (std::uint32_t j = 0; j < t; ++j) c(j) = rng.normal();
    const Eigen::VectorXd h = B * c;
    std::vector<float> hf(h.size());
    for (Eigen::Index i = 0; i < h.size(); ++i) hf[static_cast<std::size_t>(i)] = static_cast<float>(h(i));
    const std::vector<float> got = round_trip(hf, m1, m2, t);
    const double bound = sh_rank_cutoff() * largest_singular_value(B) * c.norm() + 1e-5 * h.norm();
    EXPECT_LE(l2(got, hf), bound) << m1 << "x" << m2 << " t = " << t;
  }
}

// (b) Least squares: the residual is orthogonal to every basis column while the fit has full
// rank; with truncation, B^T r is bounded by the largest dropped singular value.
TEST(ShCodec, ResidualIsOrthogonalToTheBasis) {
  for (const auto& [m1, m2, t] : {std::tuple{32, 16, 4u}, std::tuple{32, 16, 9u}, std::tuple{32, 16, 16u},
                                 std::tuple{32, 16, 25u}, std::tuple{8, 8, 4u}, std::tuple{8, 8, 16u},
                                 std::tuple{32, 16, 36u}, std::tuple{32, 16, 64u}, std::tuple{8, 8, 36u}}) {
    const Eigen::MatrixXd B = sh_design_matrix(m1, m2, t);
    const double sigma_max = largest_singular_value(B);
    const bool full_rank = sh_fit_rank(m1, m2, t) == t;
    for (const glm::dvec3 r : lobe_directions()) {
      const std::vector<float> hf = lobe(m1, m2, r, 0.03);
      const Eigen::VectorXd h = to_eigen(hf);
      const Eigen::VectorXd c = sh_fit_matrix(m1, m2, t) * h;
      const Eigen::VectorXd normal = B.transpose() * (h - B * c);
      const double limit = full_rank ? 1e-10 * sigma_max * h.norm() : sh_rank_cutoff() * sigma_max * h.norm();
      EXPECT_LE(normal.cwiseAbs().maxCoeff(), limit) << m1 << "x" << m2 << " t = " << t;

      // The codec emits exactly these coefficients (at float precision).
      const HrdfCode code = sh_codec().encode({}, hf, params_with_t(t), m1, m2);
      ASSERT_EQ(code.coefficients.size(), t);
      for (std::uint32_t j = 0; j < t; ++j)
        EXPECT_NEAR(code.coefficients[j].value, c(j), 1e-6 * c.cwiseAbs().maxCoeff()) << "j = " << j;
    }
  }
}

// Why the codec solves least squares: plain projection onto the sphere-orthonormal basis
// (c_j = sum H Y_j * 2 pi / m) ignores the missing lower hemisphere and fits worse.
TEST(ShCodec, LeastSquaresBeatsPlainProjection) {
  constexpr int m1 = 32, m2 = 16;
  for (const std::uint32_t t : {4u, 9u, 16u}) {
    const Eigen::MatrixXd B = sh_design_matrix(m1, m2, t);
    for (const glm::dvec3 r : lobe_directions()) {
      const std::vector<float> hf = lobe(m1, m2, r, 0.3);
      const Eigen::VectorXd h = to_eigen(hf);
      const Eigen::VectorXd projection = B.transpose() * h * (2.0 * std::numbers::pi / (m1 * m2));
      const double projection_error = (B * projection - h).norm();
      EXPECT_LT(l2(round_trip(hf, m1, m2, t), hf), 0.95 * projection_error) << "t = " << t;
    }
  }
}

// (c) More coefficients never increase the error of a non-band-limited HRDF, for every t
// while the fit has full rank (the spaces are nested), and along the sweep's t values and
// whole bands beyond it. (Between those, a truncated fit at t + 1 keeps a different subspace
// than at t and may be slightly worse: sh.h.)
TEST(ShCodec, MoreCoefficientsNeverIncreaseTheError) {
  constexpr int m1 = 32, m2 = 16;
  constexpr std::uint32_t kMaxT = 64;
  std::uint32_t full_rank_until = 0;
  while (full_rank_until < kMaxT && sh_fit_rank(m1, m2, full_rank_until + 1) == full_rank_until + 1) ++full_rank_until;
  EXPECT_GE(full_rank_until, 25u) << "bands 0-4 should fit without truncation at 32x16";
  for (const double s : {0.3, 0.03, 0.003}) {
    for (const glm::dvec3 r : lobe_directions()) {
      const std::vector<float> h = lobe(m1, m2, r, s);
      const double norm = l2(h, std::vector<float>(h.size(), 0.0f));
      std::vector<double> error(kMaxT + 1);
      for (std::uint32_t t = 1; t <= kMaxT; ++t) error[t] = l2(round_trip(h, m1, m2, t), h);
      // Float coefficients and decoding round at ~1e-7 of the signal.
      const auto not_worse = [&](std::uint32_t fewer, std::uint32_t more) {
        EXPECT_LE(error[more], error[fewer] + 1e-6 * norm)
            << "s = " << s << ": t = " << more << " fits worse than t = " << fewer;
      };
      for (std::uint32_t t = 2; t <= full_rank_until; ++t) not_worse(t - 1, t);
      for (const std::vector<std::uint32_t>& sequence :
           {std::vector<std::uint32_t>{1, 2, 4, 8, 16, 32, 64}, std::vector<std::uint32_t>{1, 4, 9, 16, 25, 36, 49, 64}})
        for (std::size_t k = 1; k < sequence.size(); ++k) not_worse(sequence[k - 1], sequence[k]);
      EXPECT_LT(error[kMaxT], error[1]) << "s = " << s;
    }
  }
}

// (d) check() names t, its value and the valid range.
TEST(ShCodec, CheckRejectsBadParameters) {
  EXPECT_EQ(check_message(1, 32, 16), "");
  EXPECT_EQ(check_message(256, 32, 16), "");
  EXPECT_EQ(check_message(64, 8, 8), "") << "t == m1*m2 is exactly determined";

  const std::string zero = check_message(0, 32, 16);
  EXPECT_NE(zero.find("t = 0"), std::string::npos) << zero;
  EXPECT_NE(zero.find("[1, 256]"), std::string::npos) << zero;
  const std::string big = check_message(257, 32, 16);
  EXPECT_NE(big.find("t = 257"), std::string::npos) << big;
  EXPECT_NE(big.find("[1, 256]"), std::string::npos) << big;
  const std::string under = check_message(65, 8, 8);
  EXPECT_NE(under.find("t = 65"), std::string::npos) << under;
  EXPECT_NE(under.find("m1*m2 = 64"), std::string::npos) << under;
  EXPECT_NE(under.find("[1, 64]"), std::string::npos) << under;
  const std::string no_rows = check_message(4, 0, 16);
  EXPECT_NE(no_rows.find("m1"), std::string::npos) << no_rows;
  EXPECT_NE(no_rows.find("0 x 16"), std::string::npos) << no_rows;
  const std::string negative = check_message(4, 8, -3);
  EXPECT_NE(negative.find("8 x -3"), std::string::npos) << negative;

  // encode() applies the same checks, and refuses an HRDF of the wrong size.
  const std::vector<float> h(64, 1.0f);
  EXPECT_THROW(sh_codec().encode({}, h, params_with_t(65), 8, 8), std::invalid_argument);
  EXPECT_THROW(sh_codec().encode({}, h, params_with_t(4), 8, 16), std::invalid_argument);
}

// (e) t fp16 values per HRDF and the LOD table: one cluster (no cluster map), implicit indices
// (coefficient r is basis function r) and uniform counts store nothing else.
TEST(ShCodec, ByteCostIsTwoBytesPerCoefficientAndTheLodTable) {
  for (const auto& [n, t] : {std::pair{std::size_t{0}, 16u}, std::pair{std::size_t{37}, 16u},
                            std::pair{std::size_t{1024}, 64u}, std::pair{std::size_t{5}, 1u}}) {
    HrdfCode code;
    for (std::uint32_t j = 0; j < t; ++j) code.coefficients.push_back({j, 0.5f});
    const EncodedPlane plane = make_plane(32, 16, t, std::vector<HrdfCode>(n, code));
    ASSERT_EQ(validate(plane), "");
    const std::size_t layers = n > 0 ? t : 0;
    EXPECT_EQ(sh_codec().byte_cost(plane), n * t * 2 + 8 * (layers + 1)) << "n = " << n << ", t = " << t;
  }
}

TEST(ShCodec, EncodeIsDeterministic) {
  const std::vector<float> h = lobe(32, 16, lobe_directions()[0], 0.03);
  EXPECT_EQ(sh_codec().encode({}, h, params_with_t(32), 32, 16).coefficients,
            sh_codec().encode({}, h, params_with_t(32), 32, 16).coefficients);
}

// Concurrent first use of one (m1, m2, t) returns one shared matrix, and it is a left inverse
// of the design matrix (full rank here).
TEST(ShCodec, FitMatrixIsCachedAndThreadSafe) {
  constexpr int m1 = 24, m2 = 12;
  constexpr std::uint32_t t = 20;
  std::vector<const Eigen::MatrixXd*> seen(4, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < seen.size(); ++k) threads.emplace_back([&, k] { seen[k] = &sh_fit_matrix(m1, m2, t); });
  for (std::thread& thread : threads) thread.join();
  for (const Eigen::MatrixXd* p : seen) EXPECT_EQ(p, seen[0]);
  const Eigen::MatrixXd& fit = *seen[0];
  ASSERT_EQ(fit.rows(), t);
  ASSERT_EQ(fit.cols(), m1 * m2);
  ASSERT_EQ(sh_fit_rank(m1, m2, t), t);
  const Eigen::MatrixXd identity = fit * sh_design_matrix(m1, m2, t);
  EXPECT_LT((identity - Eigen::MatrixXd::Identity(t, t)).cwiseAbs().maxCoeff(), 1e-9);
}

} // namespace
} // namespace slf::cook
