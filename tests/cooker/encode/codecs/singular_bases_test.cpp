// SPDX-License-Identifier: Apache-2.0
// The orthogonal factors of CEOB's training (singular_bases.h): finite, orthonormal and exact
// on the rank-deficient matrices where Eigen 3.4.0's divide-and-conquer SVD is not.
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "slf/cook/encode/codecs/singular_bases.h"

namespace slf::cook {
namespace {

using Eigen::MatrixXd;

double orthogonality_defect(const MatrixXd& q) {
  return ((q.transpose() * q) - MatrixXd::Identity(q.cols(), q.cols())).cwiseAbs().maxCoeff();
}

void expect_exact_bases(const MatrixXd& y) {
  const auto [p, w] = singular_bases(y);
  ASSERT_TRUE(p.allFinite());
  ASSERT_TRUE(w.allFinite());
  EXPECT_LT(orthogonality_defect(p), 1e-9);
  EXPECT_LT(orthogonality_defect(w), 1e-9);
  // P^T Y W is diagonal with the singular values: Y = P Sigma W^T.
  MatrixXd sigma = p.transpose() * y * w;
  const double scale = y.norm();
  for (Eigen::Index i = 0; i < sigma.rows(); ++i) sigma(i, i) = 0.0;
  EXPECT_LT(sigma.norm(), 1e-10 * scale);
  const MatrixXd q = polar_factor(y);
  ASSERT_TRUE(q.allFinite());
  EXPECT_LT(orthogonality_defect(q), 1e-9);
}

// The Z of CEOB's V update (Eq. 2) for a cluster of 8 HRDFs of content/cornell_metals'
// MirrorRing (Y plane, tau = 8, t = 16): rank 9 of 16 to double precision. Eigen's BDCSVD
// returns NaN singular vectors for it, which passed the orthonormality check that guarded it
// (NaN compares false, and maxCoeff may skip NaNs): training produced a NaN dictionary and the
// cook stopped with "a bug in the cooker".
TEST(SingularBases, FiniteWhereDivideAndConquerReturnsNan) {
  constexpr std::array<double, 256> kZ{
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0.009360716126495059, 0.33639769088360699, 0.26823494565722289, -0.24138628436379889, 0, 8.3563543346785345e-07, 0, 1.9392073367433305, 2.1509392993738002e-08, -0.19309778329244609, -1.3798238095145368, 0,
    0, 0, 0, 0, 0.014090787043283684, 0.2267922524077183, 1.4921026234683055, -0.1438261734730919, 0, 6.2017911003693872e-07, 0, 2.1707616565031977, 5.3293075470028238e-08, -0.83037458690750166, -1.7184077604344534, 0,
    0, 0, 0, 0, 0.012438660539211411, 0.1612327386326107, 0.089800222942814797, -0.1038257120708858, 0, 6.1109669917077196e-07, 0, 1.1015643827864212, 2.3844303812109516e-08, -0.15059480257457755, -0.97489960608197468, 0,
    0, 0, 0, 0, 0.07738710961034316, 0.07659900265620638, 0.071501231899312595, -0.17683348892838613, 0, 3.1250305325234121e-07, 0, 0.73586729551414809, -5.1972162206344733e-08, -0.051129929531044088, -0.47591675277246243, 0,
    0, 0, 0, 0, 0.0062313477138094923, 0.067840490775135126, 0.10165746372010534, -0.13120626217564707, 0, 2.8747954362336168e-07, 0, 1.1193442177395054, 8.9612007692528193e-09, -0.083623863832265569, -0.89044733969720979, 0,
    0, 0, 0, 0, 0.0078944032563107291, 0.17600263534278943, 0.083711568981609488, -0.11213753426940939, 0, 1.6961567077050596e-06, 0, 1.0502750651181749, 7.1118996047111776e-08, -0.089902338160820189, -0.86257025720892133, 0,
    0, 0, 0, 0, 0.0085109377900978531, 0.056524361492078491, 0.093282880763909018, -0.14096854773104786, 0, 1.2647719797573091e-06, 0, 1.4721214406898333, 1.0199243676551533e-06, -0.090404212306230455, -0.83991622056492188, 0,
    0, 0, 0, 0, 0.0077778150716069907, 0.52931938301989445, 0.11175405245013199, -2.1265228963629839, 0, 1.4068402473434992e-06, 0, 1.0604715533380531, -5.9945473290940115e-08, -0.042240303651496017, -1.0133607478674163, 0,
    0, 0, 0, 0, 0.0078170481209803733, 0.28991304845372867, 0.11193216215474794, -0.25285221784819006, 0, 7.1742008823191797e-07, 0, 1.2730639679234221, 9.0451874414861651e-08, -0.10620995294337407, -0.95569715101401798, 0,
    0, 0, 0, 0, 0.0077106850133406317, 0.017219182265492832, 0.11652188991591765, -0.37457118406940604, 0, 7.7182669063022873e-07, 0, 1.0559585136109153, 3.3331557625713176e-08, -0.10936763633151608, -0.67397753920906012, 0,
    0, 0, 0, 0, 0.0069054911013351596, 0.18304025938128438, 0.082124171474332083, -0.1819049835077039, 0, 2.1650325176494412e-05, 0, 1.1114486670678687, 3.4425150062363189e-07, -0.068620851160861779, -0.89951134663558097, 0,
    0, 0, 0, 0, -0.0023474376289166774, 0.75566143539623076, -0.025481666694172886, 0.033238565420616435, 0, 4.4317441661711025e-05, 0, 55.02460903892559, -1.0173009977371285e-07, 0.015837631843406384, -45.408043767805403, 0,
    0, 0, 0, 0, -0.0076146767452815855, 7.6631124051638491, -0.012639270434643059, -0.012858611162997182, 0, 1.1558594359866423e-06, 0, 102.37322856035016, -7.6139196569003422e-08, 0.051500058252297726, -74.777612723684697, 0,
    0, 0, 0, 0, 0.0034309369360969351, 0.45795586109233244, 0.042775923075993212, -0.2805187968712472, 0, 9.1864568792576763e-07, 0, 2.6462630313577415, 5.2246653132368926e-08, -0.057267525003832732, -1.9332892433110269, 0,
    0, 0, 0, 0, -0.00050962487648145889, 12.239002094547155, -0.0101767065325314, 0.10710953635962675, 0, 6.8206022310482173e-07, 0, 42.363866336192771, 7.0889329607034959e-08, 0.0050462081595268743, -33.06450868058289, 0,
  };
  MatrixXd z(16, 16);
  for (int r = 0; r < 16; ++r)
    for (int c = 0; c < 16; ++c) z(r, c) = kZ[static_cast<std::size_t>(r * 16 + c)];
  {
    const Eigen::BDCSVD<MatrixXd> bdc(z, Eigen::ComputeFullU | Eigen::ComputeFullV);
    if (bdc.matrixU().allFinite() && bdc.matrixV().allFinite())
      GTEST_LOG_(INFO) << "this Eigen's BDCSVD is finite on the mirror's Z (Debian 12's 3.4.0 is not)";
  }
  expect_exact_bases(z);
  // The largest singular values, as Jacobi gives them (BDCSVD said 7.1174 for the second).
  const Eigen::JacobiSVD<MatrixXd> jacobi(z);
  const auto [p, w] = singular_bases(z);
  const MatrixXd sigma = p.transpose() * z * w;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::abs(sigma(i, i)), jacobi.singularValues()[i], 1e-9 * jacobi.singularValues()[0]);
}

// Rank-1 24 x 24, the case of issue 8 (BDCSVD's vectors off orthogonal by up to 5e-2).
TEST(SingularBases, OrthonormalOnRankOneMatrices) {
  Eigen::VectorXd a(24), b(24);
  for (int i = 0; i < 24; ++i) {
    a[i] = std::sin(0.3 * i) + 0.1;
    b[i] = std::cos(0.7 * i);
  }
  expect_exact_bases(a * b.transpose());
  expect_exact_bases(MatrixXd::Zero(16, 16) + a.head(16) * a.head(16).transpose());
}

// An HRDF is m1 x m2 (32 x 16): CEOB's exemplars start as its full singular bases. A
// reconstruction check that assumed a square matrix multiplied 32 columns by 16 singular
// values (an Eigen assertion in the sanitizer build, out-of-bounds reads without it).
TEST(SingularBases, RectangularMatricesGetFullBases) {
  MatrixXd y(32, 16);
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 16; ++c) y(r, c) = std::exp(-0.01 * (r - 12) * (r - 12) - 0.05 * (c - 5) * (c - 5)) + 0.01 * std::sin(r * c);
  const auto [p, w] = singular_bases(y);
  ASSERT_EQ(p.rows(), 32);
  ASSERT_EQ(p.cols(), 32);
  ASSERT_EQ(w.rows(), 16);
  ASSERT_EQ(w.cols(), 16);
  EXPECT_LT(orthogonality_defect(p), 1e-9);
  EXPECT_LT(orthogonality_defect(w), 1e-9);
  // P^T Y W is zero off its diagonal (32 x 16).
  MatrixXd s = p.transpose() * y * w;
  for (int i = 0; i < 16; ++i) s(i, i) = 0.0;
  EXPECT_LT(s.norm(), 1e-10 * y.norm());
  // A rank-1 rectangular matrix, where the divide-and-conquer vectors fail most often.
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(32, 0.1, 1.0), b = Eigen::VectorXd::LinSpaced(16, 1.0, 0.2);
  const auto [p1, w1] = singular_bases(a * b.transpose());
  EXPECT_LT(orthogonality_defect(p1), 1e-9);
  EXPECT_LT(orthogonality_defect(w1), 1e-9);
}

TEST(SingularBases, FullRankMatricesFactoriseExactly) {
  MatrixXd y(32, 32);
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 32; ++c) y(r, c) = std::sin(1.7 * r + 0.31 * c * c) + (r == c ? 3.0 : 0.0);
  expect_exact_bases(y);
  // The polar factor of an orthogonal matrix is itself.
  const MatrixXd q = polar_factor(y);
  EXPECT_LT((polar_factor(q) - q).cwiseAbs().maxCoeff(), 1e-12);
}

// The polar factor maximises tr(U^T Y) over orthogonal U (Procrustes, Eq. 2), whose maximum is
// the sum of Y's singular values: checked against Jacobi's SVD on a full-rank matrix, on
// rank-deficient ones (a Y that only some coefficient rows reach) and on graded singular values
// down to 1e-15 of the largest, where the eigendecomposition of Y^T Y alone cannot resolve the
// small directions (it fell short by up to 1e-7 of the maximum on matrices from training).
TEST(SingularBases, PolarFactorReachesTheProcrustesMaximum) {
  const auto matrix = [](int n, int seed) {
    MatrixXd m(n, n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) m(r, c) = std::sin(0.37 * seed + 1.3 * r + 0.71 * c + 0.05 * r * c);
    return m;
  };
  const auto orthogonal = [&](int n, int seed) { return Eigen::HouseholderQR<MatrixXd>(matrix(n, seed)).householderQ() * MatrixXd::Identity(n, n); };
  std::vector<MatrixXd> cases;
  for (int n : {16, 32}) {
    cases.push_back(matrix(n, 1) + 2.0 * MatrixXd::Identity(n, n)); // full rank
    cases.push_back(1e-160 * cases.back());                           // Y^T Y underflows unless scaled
    for (int rank : {1, 5, n / 2}) {
      MatrixXd y = MatrixXd::Zero(n, n);
      for (int j = 0; j < rank; ++j) y.col(3 * j % n) = matrix(n, 2 + j).col(j); // only some columns reached
      cases.push_back(y);
    }
    Eigen::VectorXd graded(n);
    for (int j = 0; j < n; ++j) graded[j] = std::pow(10.0, -15.0 * j / (n - 1));
    cases.push_back(orthogonal(n, 3) * graded.asDiagonal() * orthogonal(n, 4).transpose());
  }
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const MatrixXd& y = cases[c];
    const MatrixXd u = polar_factor(y);
    ASSERT_TRUE(u.allFinite()) << "case " << c;
    EXPECT_LT(orthogonality_defect(u), 1e-12) << "case " << c;
    const double best = Eigen::JacobiSVD<MatrixXd>(y).singularValues().sum();
    EXPECT_GE((u.transpose() * y).trace(), best * (1.0 - 1e-13)) << "case " << c;
  }
}

} // namespace
} // namespace slf::cook
