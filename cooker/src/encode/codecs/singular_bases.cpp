// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/encode/codecs/singular_bases.h"

#include <cmath>

#include <Eigen/Dense>

namespace slf::cook {
namespace {

using Eigen::MatrixXd;

// Whether the columns of q are finite and orthonormal to near machine precision. allFinite
// first: a NaN makes every comparison false, and Eigen's maxCoeff may skip NaNs, so without it
// a matrix of NaNs passed this test (training diverged to NaN on a mirror's 16 x 16 Z).
bool orthonormal(const MatrixXd& q) {
  return q.allFinite() && ((q.transpose() * q) - MatrixXd::Identity(q.cols(), q.cols())).cwiseAbs().maxCoeff() < 1e-9;
}

// Whether P diag(sigma) W^T reproduces y to near machine precision (relative to ||y||). y may
// be rectangular (an HRDF is m1 x m2): sigma has min(rows, cols) values, and only that many
// columns of P and W take part.
template <class Sigma>
bool reconstructs(const MatrixXd& y, const MatrixXd& p, const Sigma& sigma, const MatrixXd& w) {
  const Eigen::Index r = sigma.size();
  if (!sigma.allFinite() || p.rows() != y.rows() || w.rows() != y.cols() || p.cols() < r || w.cols() < r) return false;
  const double scale = y.norm();
  return (p.leftCols(r) * sigma.asDiagonal() * w.leftCols(r).transpose() - y).norm() <= 1e-10 * scale;
}

} // namespace

// Eigen 3.4.0's BDCSVD returns singular vectors that are not orthogonal for rank-deficient
// matrices of 16 rows or more (defects up to 5e-2 measured on rank-1 24 x 24 inputs: issue 8),
// and on one rank-deficient 16 x 16 Z of a mirror's cluster it returned NaN vectors and a wrong
// second singular value (7.12 against Jacobi's 9.55; tests/cooker/encode/codecs/
// singular_bases_test.cpp keeps that matrix). Jacobi is orthogonal on every rank but twice as
// slow at 32 x 32 (0.70 against 0.36 ms here), so it only redoes the rare factorisations that
// fail the checks (a few products of the matrix's size).
std::pair<MatrixXd, MatrixXd> singular_bases(const MatrixXd& y) {
  {
    const Eigen::BDCSVD<MatrixXd> svd(y, Eigen::ComputeFullU | Eigen::ComputeFullV);
    if (orthonormal(svd.matrixU()) && orthonormal(svd.matrixV()) &&
        reconstructs(y, svd.matrixU(), svd.singularValues(), svd.matrixV()))
      return {svd.matrixU(), svd.matrixV()};
  }
  const Eigen::JacobiSVD<MatrixXd> svd(y, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return {svd.matrixU(), svd.matrixV()};
}

namespace {

// The polar factor from the eigendecomposition of Y^T Y = W Lambda W^T, which takes half the time
// of the SVD at 16 x 16 and two thirds at 32 x 32 (the Procrustes updates were 40 % of CEOB's
// training). Where sigma_i = sqrt(lambda_i) is well above the rounding of Y^T Y, p_i = Y w_i /
// sigma_i is the left singular vector (orthonormalised by a QR, which also completes the basis).
// The directions below that (sigma_i < 1e-6 sigma_max: the rank deficiency of a Y that only some
// coefficient rows reach) are poorly resolved by Y^T Y, so Y restricted to them (both sides'
// complements) is factored the same way in turn, and its polar factor added; below 1e-18 of
// sigma_max, or past that, any orthogonal completion serves (their part of tr(U^T Y) is
// rounding). Without the complements, tr(U^T Y) fell short of the SVD's by up to 1e-7 of itself
// on matrices dumped from training; with them, by 9e-15 (the SVD's own rounding).
MatrixXd polar_by_eigen(const MatrixXd& unscaled, int depth = 0) {
  const Eigen::Index n = unscaled.rows();
  // The polar factor does not depend on Y's scale, and Y^T Y would underflow below 1e-154 (all
  // eigenvalues 0: an orthogonal matrix, but not the polar factor) or overflow above 1e154. Far
  // from both, Y is used as it is; else scaled by a power of two to largest entry 1, which rounds
  // nothing.
  const double largest = unscaled.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) return MatrixXd::Identity(n, n); // Y = 0: every orthogonal U is a maximiser
  int exponent = 0;
  std::frexp(largest, &exponent);
  const MatrixXd y = largest > 1e-100 && largest < 1e100 ? unscaled : MatrixXd(unscaled * std::ldexp(1.0, -exponent));
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(y.transpose() * y);
  if (eigen.info() != Eigen::Success) return MatrixXd(); // the caller falls back to the SVD
  const Eigen::VectorXd& lambda = eigen.eigenvalues();         // ascending
  const MatrixXd w = eigen.eigenvectors().rowwise().reverse(); // columns by descending lambda
  Eigen::Index resolved = 0;
  while (resolved < n && lambda[n - 1 - resolved] > 1e-12 * lambda[n - 1]) ++resolved;
  MatrixXd p = y * w.leftCols(resolved);
  for (Eigen::Index j = 0; j < resolved; ++j) p.col(j) /= std::sqrt(lambda[n - 1 - j]);
  const Eigen::HouseholderQR<MatrixXd> qr(p);
  MatrixXd q = qr.householderQ() * MatrixXd::Identity(n, n);
  for (Eigen::Index j = 0; j < resolved; ++j)
    if (q.col(j).dot(p.col(j)) < 0.0) q.col(j) = -q.col(j);
  MatrixXd u = q.leftCols(resolved) * w.leftCols(resolved).transpose();
  if (resolved < n) {
    const MatrixXd left = q.rightCols(n - resolved), right = w.rightCols(n - resolved);
    const MatrixXd rest = left.transpose() * y * right;
    MatrixXd inner = MatrixXd::Identity(n - resolved, n - resolved);
    if (depth < 2 && rest.squaredNorm() > 0.0) {
      inner = polar_by_eigen(rest, depth + 1);
      if (inner.size() == 0) return inner;
    }
    u += left * inner * right.transpose();
  }
  return u;
}

} // namespace

MatrixXd polar_factor(const MatrixXd& y) {
  if (y.rows() == y.cols() && y.allFinite())
    if (MatrixXd u = polar_by_eigen(y); u.size() > 0 && orthonormal(u)) return u;
  const auto [p, w] = singular_bases(y);
  return p * w.transpose();
}

} // namespace slf::cook
