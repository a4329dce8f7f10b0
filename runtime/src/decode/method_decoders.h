// SPDX-License-Identifier: Apache-2.0
// Per-method halves of decode.h, one file each; the method table (core/method.cpp) names them
// and decode.cpp dispatches through it. Cells here are in the
// encoded resolution (plane.m1 x plane.m2).
#pragma once

#include <cstddef>
#include <span>

#include "slf/core/encoded_plane.h"

namespace slf::detail {

float ceob_decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2);
void ceob_decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out);
float cpca_decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2);
void cpca_decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out);
float sh_decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2);
void sh_decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out);
float ksvd_decode_sample(const EncodedPlane& p, std::size_t i, int xi1, int xi2);
void ksvd_decode_hrdf(const EncodedPlane& p, std::size_t i, std::span<float> out);

} // namespace slf::detail
