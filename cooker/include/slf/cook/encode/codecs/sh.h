// SPDX-License-Identifier: Apache-2.0
// The spherical-harmonics codec. based on: Sloan et al. 2003 (the SH baseline of the paper's
// Figure 4): every HRDF is the series sum_j c_j Y_j(w) over the first t real SH basis
// functions (sh_basis.h, j = l(l+1) + m), one global analytic basis with no dictionary and no
// clusters.
//
// The HRDF lives on the upper hemisphere only, where the full-sphere SH basis is not
// orthogonal, so plain projection (c_j = integral of H Y_j) is not the best fit. Instead the
// codec solves the discrete least-squares problem min_c ||B c - h|| over the m1*m2 cell
// centres that the reference decoder evaluates at (B(alpha, j) = Y_j(cell_direction(alpha))),
// with a truncated SVD: on the hemisphere the odd and even bands nearly coincide, B's
// condition number grows quickly with the band (about 1.3e5 at t = 64, 32 x 16 cells; coarse
// grids lose rank early: 8 x 8 keeps 20 of 21 directions at t = 21 and 43 of 64 at t = 64),
// and singular values below sh_rank_cutoff() of the largest would only produce huge
// coefficients that fp16 storage turns into noise (or overflow).
//
// Consequences a caller should know:
// - While the fit has full rank (sh_fit_rank(m1, m2, t) == t; at 32 x 16 for t <= 30) the
//   fits are nested and the error never grows with t. Past that, the truncated fit at t + 1
//   keeps a different subspace than at t and can be worse (measured on glossy lobes at
//   32 x 16: up to 4%, and 40% where the error is already ~2e-4 of the peak, from t = 58 to
//   59); along whole bands and the powers of two it still decreases.
// - Coefficients are not nested: the first p coefficients of a t-term fit are not the p-term
//   fit, and because the hemisphere fit cancels large coefficients against each other, such
//   a prefix can be far worse than the p-term fit (for a lobe of width 0.03, the 32-term prefix
//   of a 64-term fit has 20x the RMSE of the 32-term fit). Band order is still the order that
//   makes a prefix a band-limited function; an LOD level needs its own fit.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "slf/cook/encode/codec.h"

namespace slf::cook {

// The SH codec (Method::sh). Lives for the program's lifetime; stateless apart from a
// thread-safe cache of fit matrices.
const Codec& sh_codec();

// B: the m1*m2 x t design matrix, B(alpha, j) = Y_j at the centre of cell alpha
// (alpha = xi2 + xi1*m2, concentric_map.h). Requires m1, m2 > 0, 1 <= t <= (kShMaxBand+1)^2.
Eigen::MatrixXd sh_design_matrix(int m1, int m2, std::uint32_t t);

// Singular values of B below this fraction of the largest are dropped from the fit. It is
// fp16's unit roundoff (2^-11): keeping a direction of singular value sigma costs about
// 2^-11 * sigma_max / sigma times its data component in coefficient rounding, dropping it
// costs the component itself, so below this ratio dropping is the better trade. Measured on
// lobes exp(-(1 - w.r)/s), s = 0.3 .. 0.003, at 32 x 16 (it first drops a direction at
// t = 31): the fit's float error is within 2.5% of the untruncated fit's for t <= 64, and
// after fp16 rounding it is up to 2x lower at t = 64 (s = 0.03); untruncated, t = 100
// coefficients overflow fp16.
inline constexpr double sh_rank_cutoff() { return 0x1.0p-11; }

// The truncated pseudo-inverse of sh_design_matrix(m1, m2, t) (t x m1*m2): coefficients are
// sh_fit_matrix(...) * h. Computed once per (m1, m2, t) and cached for the program's
// lifetime; safe to call from any thread, and the returned reference stays valid. Same
// preconditions as sh_design_matrix.
const Eigen::MatrixXd& sh_fit_matrix(int m1, int m2, std::uint32_t t);

// Singular values of sh_design_matrix(m1, m2, t) that the fit keeps (<= t).
std::uint32_t sh_fit_rank(int m1, int m2, std::uint32_t t);

} // namespace slf::cook
