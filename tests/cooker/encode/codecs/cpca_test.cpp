// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/encode/codecs/cpca.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "cooker/test_data.h"
#include "slf/cook/encode/encode_plane.h"
#include "slf/cook/measure/metrics.h"

namespace slf::cook {
namespace {

using testing::as_set;
using testing::lobe_plane;

Eigen::MatrixXd centred(const HrdfPlane& p) {
  Eigen::MatrixXd f(static_cast<Eigen::Index>(p.n), static_cast<Eigen::Index>(p.hrdf_size()));
  for (std::size_t i = 0; i < p.n; ++i)
    for (std::size_t a = 0; a < p.hrdf_size(); ++a) f(i, a) = p.hrdf(i)[a];
  f.rowwise() -= f.colwise().mean();
  return f;
}

// Truncating to k components must give the Eckart-Young error: the sum of the squared
// trailing singular values of the centred data (Eigen's SVD as the oracle).
void expect_equals_svd_truncation(const HrdfPlane& p, std::uint32_t k) {
  const Eigen::MatrixXd f = centred(p);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(f);
  const Eigen::VectorXd sigma = svd.singularValues();
  double tail = 0.0;
  for (Eigen::Index j = k; j < sigma.size(); ++j) tail += sigma[j] * sigma[j];

  const std::vector<std::uint32_t> one_cluster(p.n, 0);
  const EncodedPlane e = encode_plane(p, one_cluster, cpca_codec(), {.k = k}, {.round_to_fp16 = false});
  const PlaneMetrics m = compare_encoded(p, e, 1.0);
  const double total = f.squaredNorm();
  // Relative to the tail itself (plus float storage's floor), so a several-fold error in a
  // small tail cannot hide under the data's total energy.
  EXPECT_NEAR(m.sum_squared_error, tail, 1e-2 * tail + 1e-9 * total) << "n = " << p.n << ", k = " << k;

  const CpcaModel model = train_cpca(as_set(p), k, 1);
  for (std::uint32_t j = 0; j < std::min<std::uint32_t>(k, static_cast<std::uint32_t>(sigma.size())); ++j)
    EXPECT_NEAR(model.eigenvalues[j], sigma[j] * sigma[j], 1e-6 * sigma[j] * sigma[j] + 1e-12 * sigma[0] * sigma[0])
        << "component " << j;
}

TEST(Cpca, EqualsSvdTruncationWhenClusterIsSmallerThanHrdf) {
  const HrdfPlane p = lobe_plane(40, 16, 8, 3); // nc = 40 < m = 128
  for (std::uint32_t k : {1u, 4u, 16u}) expect_equals_svd_truncation(p, k);
}

TEST(Cpca, EqualsSvdTruncationWhenClusterIsLargerThanHrdf) {
  const HrdfPlane p = lobe_plane(300, 8, 4, 4); // nc = 300 > m = 32
  for (std::uint32_t k : {1u, 5u, 12u}) expect_equals_svd_truncation(p, k);
}

TEST(Cpca, ComponentsAreOrthonormalEvenBeyondTheRank) {
  const HrdfPlane p = lobe_plane(5, 8, 4, 5); // rank <= 4 after centring, ask for 10
  const CpcaModel model = train_cpca(as_set(p), 10, 2);
  const Eigen::Index m = 32;
  const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> v(
      model.dictionary.data() + m, m, 10);
  const Eigen::MatrixXd gram = v.cast<double>().transpose() * v.cast<double>() / static_cast<double>(m); // stored as sqrt(m) V
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(10, 10)).norm(), 1e-5);
  for (std::size_t j = 4; j < 10; ++j) EXPECT_NEAR(model.eigenvalues[j], 0.0, 1e-9);
  // With k >= rank the reconstruction is exact.
  const std::vector<std::uint32_t> zeros(p.n, 0);
  const EncodedPlane e = encode_plane(p, zeros, cpca_codec(), {.k = 10}, {.round_to_fp16 = false});
  EXPECT_LT(compare_encoded(p, e, 1.0).rmse, 1e-5);
}

TEST(Cpca, SingleHrdfClusterIsItsMean) {
  const HrdfPlane p = lobe_plane(1, 8, 4, 6);
  const std::vector<std::uint32_t> zeros(1, 0);
  const EncodedPlane e = encode_plane(p, zeros, cpca_codec(), {.k = 3}, {.round_to_fp16 = false});
  EXPECT_LT(compare_encoded(p, e, 1.0).rmse, 1e-6);
}

TEST(Cpca, ByteCostCountsDictionaryCoefficientsAndClusterIds) {
  const HrdfPlane p = lobe_plane(64, 8, 4, 7);
  std::vector<std::uint32_t> ids(p.n);
  for (std::size_t i = 0; i < p.n; ++i) ids[i] = static_cast<std::uint32_t>(i % 4);
  const EncodedPlane e = encode_plane(p, ids, cpca_codec(), {.k = 6});
  // 4 clusters x (mean + 6 components) x 32 values x 2 bytes + 64 x 6 x 2 + 64 ids x 2 bits,
  // and the LOD table's 7 starts; counts are uniform and indices implicit, so neither is stored.
  EXPECT_EQ(cpca_codec().byte_cost(e), 4u * 7 * 32 * 2 + 64u * 6 * 2 + 16u + 7u * 8);
}

TEST(Cpca, RejectsBadK) {
  EXPECT_THROW(cpca_codec().check({.k = 0}, 8, 4), std::invalid_argument);
  try {
    cpca_codec().check({.k = 33}, 8, 4);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k = 33"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace slf::cook
