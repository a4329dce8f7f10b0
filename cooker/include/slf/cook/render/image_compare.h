// SPDX-License-Identifier: Apache-2.0
// Comparing rendered images: the image-space PSNR of a render against a path-traced reference,
// the box filter that turns an N x N supersampled render into the pixel integral a path tracer
// estimates, and side-by-side strips for looking at several renders of one view.
#pragma once

#include <span>

#include "slf/cook/render/image_io.h"

namespace slf::cook {

// PSNR over linear RGB, every pixel and channel, with the reference's brightest channel value
// as the peak (in a scene with visible lights, the light: as the cook's Eq. 5 peak is the
// brightest light). +inf for identical images. Throws std::invalid_argument when the sizes
// differ or the reference is black.
double image_psnr(const RgbImage& image, const RgbImage& reference);

// The mean of each n x n block (n >= 1; the size must be a multiple of n).
RgbImage box_filter(const RgbImage& fine, int n);

// The images left to right on one strip (all of one size), `gap` black pixels between them.
RgbImage side_by_side(std::span<const RgbImage> images, int gap = 4);

} // namespace slf::cook
