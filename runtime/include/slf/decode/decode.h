// SPDX-License-Identifier: Apache-2.0
// CPU reference decoders: the ground truth that the GPU shaders are tested against, and what
// the cooker uses to measure its own reconstructions.
//
// Preconditions: `plane` passed validate() (encoded_plane.h) and i < plane.n(); cells are in
// the full resolution (full_m1() x full_m2()). Under these, the functions never fail and are
// safe to call from any thread; decode_sample never allocates, decode_hrdf only grows a
// thread-local scratch buffer for subsampled planes.
#pragma once

#include <cstddef>
#include <span>

#include "slf/core/encoded_plane.h"

namespace slf {

// One element H_i(xi1, xi2): Eq. 3 (CPCA), Eq. 4 (CEOB), the SH series at the cell's centre
// direction, or the sparse atom sum (K-SVD).
float decode_sample(const EncodedPlane& plane, std::size_t i, int xi1, int xi2);

// The whole HRDF i into out (full_m1() * full_m2() values, row-major).
void decode_hrdf(const EncodedPlane& plane, std::size_t i, std::span<float> out);

} // namespace slf
