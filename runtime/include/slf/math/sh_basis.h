// SPDX-License-Identifier: Apache-2.0
// Real spherical harmonics, orthonormal over the sphere, in the usual (l, m) order: basis
// function j = l(l+1) + m for band l, -l <= m <= l. Used by the SH codec (Sloan et al. 2003)
// to fit HRDFs and by the reference decoder and shaders to evaluate them.
//
// Y_l^0 = K_l^0 P_l^0(cos t); Y_l^m = sqrt(2) K_l^m cos(m p) P_l^m(cos t) for m > 0 and
// sqrt(2) K_l^|m| sin(|m| p) P_l^|m|(cos t) for m < 0, with K_l^m = sqrt((2l+1)/(4 pi)
// (l-m)!/(l+m)!) and P_l^m without the Condon-Shortley phase.
#pragma once

#include <span>

#include <glm/vec3.hpp>

namespace slf {

inline constexpr int kShMaxBand = 15; // up to 256 basis functions

// Writes the first out.size() basis functions (out.size() <= (kShMaxBand+1)^2) at the unit
// direction w. Thread-safe, no allocation.
void sh_eval(glm::vec3 w, std::span<double> out);

} // namespace slf
