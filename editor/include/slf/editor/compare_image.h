// SPDX-License-Identifier: Apache-2.0
// The editor's image comparisons, on linear radiance images with no GL: the error view against
// the reference (absolute difference with a gain, or a false-colour heat map with its scale),
// the split-screen wipe, and frame-time percentiles. The results are linear RGB too, so the
// window and the PNG screenshot (write_image) show the same colours.
#pragma once

#include <span>
#include <vector>

#include "slf/cook/render/image_io.h"

namespace slf::editor {

// |image - reference| per channel, times `gain`. Same size required (std::invalid_argument).
cook::RgbImage abs_difference(const cook::RgbImage& image, const cook::RgbImage& reference, float gain);

struct HeatMap {
  cook::RgbImage image;  // the colour of each pixel's error, linear RGB
  float scale = 0.0f;    // the error the top of the colour scale stands for
  float max_error = 0.0f;
};
// Per pixel the luminance error |Y(image) - Y(reference)| (Rec. 709 weights), mapped onto a
// dark-blue, cyan, green, yellow, red scale from 0 to `scale`; scale <= 0: the 99th percentile
// of the image's errors (a light's silhouette or a firefly does not take the whole scale; the
// top 1% is red). Same size required.
HeatMap heat_map(const cook::RgbImage& image, const cook::RgbImage& reference, float scale = 0.0f);
// The scale heat_map takes when given none: the 99th percentile of the luminance errors (the
// largest where that is 0). The panel puts every view on the largest of theirs, so that colours
// compare across views.
float automatic_heat_scale(const cook::RgbImage& image, const cook::RgbImage& reference);
// The colour (linear RGB) of `t` in [0, 1] on the heat map's scale; clamped outside.
glm::vec3 heat_colour(float t);

// Left of column round(x * width) from `left`, the rest from `right`, with a one-pixel white
// line at the split. Same size required; x in [0, 1].
cook::RgbImage wipe(const cook::RgbImage& left, const cook::RgbImage& right, float x);

struct Percentiles {
  double p50 = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;
  std::size_t count = 0;
};
// Nearest-rank percentiles of `samples` (all zero when empty).
Percentiles percentiles(std::span<const double> samples);

} // namespace slf::editor
