// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/encode/codecs/singular_bases.h"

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

MatrixXd polar_factor(const MatrixXd& y) {
  const auto [p, w] = singular_bases(y);
  return p * w.transpose();
}

} // namespace slf::cook
