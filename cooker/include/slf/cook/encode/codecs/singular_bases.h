// SPDX-License-Identifier: Apache-2.0
// The orthogonal factors CEOB's training needs (Eq. 2): the singular bases of a small square
// matrix and the orthogonal factor of its polar decomposition, checked so that a factorisation
// that came back wrong is never used.
#pragma once

#include <utility>

#include <Eigen/Core>

namespace slf::cook {

// (P, W) with Y = P Sigma W^T, both square and orthogonal to near machine precision (P is
// rows x rows, W cols x cols: the full bases, for the exemplar starts of an m1 x m2 HRDF as for
// the square Procrustes matrices). Eigen 3.4.0's divide-and-conquer SVD (Debian 12's) is tried
// first, for speed, and its result is kept only where it is finite, orthonormal and
// reconstructs Y; otherwise two-sided Jacobi, which is orthogonal on every rank, redoes it. Y
// must be finite.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> singular_bases(const Eigen::MatrixXd& y);

// Y (Y^T Y)^(-1/2) = P W^T from the SVD Y = P Sigma W^T (Eq. 2): the orthogonal matrix closest
// to Y, maximising tr(U^T Y). Computed from the eigendecomposition of Y^T Y, its poorly resolved
// small directions factored again on their own (twice as fast as the SVD at 16 x 16, 1.5x at
// 32 x 32), and from singular_bases where that fails; stable when Y is near singular, where the
// inverse square root is not. Y must be square.
Eigen::MatrixXd polar_factor(const Eigen::MatrixXd& y);

} // namespace slf::cook
