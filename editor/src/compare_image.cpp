// SPDX-License-Identifier: Apache-2.0
#include "slf/editor/compare_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/common.hpp>

namespace slf::editor {
namespace {

void require_same_size(const cook::RgbImage& a, const cook::RgbImage& b, const char* what) {
  if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size())
    throw std::invalid_argument(fmt::format("{}: {}x{} against {}x{}", what, a.width, a.height, b.width, b.height));
}

float luminance(const glm::vec3& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

} // namespace

cook::RgbImage abs_difference(const cook::RgbImage& image, const cook::RgbImage& reference, float gain) {
  require_same_size(image, reference, "abs_difference");
  cook::RgbImage out{image.width, image.height, std::vector<glm::vec3>(image.pixels.size())};
  for (std::size_t i = 0; i < image.pixels.size(); ++i) out.pixels[i] = gain * glm::abs(image.pixels[i] - reference.pixels[i]);
  return out;
}

glm::vec3 heat_colour(float t) {
  // Stops in sRGB (easy to read on screen), decoded to linear so the display encodes them back.
  static constexpr std::array<std::array<float, 3>, 5> kStops{{
      {0.05f, 0.05f, 0.35f}, // no error: dark blue
      {0.0f, 0.75f, 0.95f},  // cyan
      {0.1f, 0.85f, 0.2f},   // green
      {1.0f, 0.9f, 0.0f},    // yellow
      {0.95f, 0.1f, 0.05f},  // the scale's top: red
  }};
  const float x = std::clamp(std::isfinite(t) ? t : 1.0f, 0.0f, 1.0f) * static_cast<float>(kStops.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(x), kStops.size() - 2);
  const float f = x - static_cast<float>(i);
  glm::vec3 c;
  for (int k = 0; k < 3; ++k) c[k] = cook::srgb_decode((1.0f - f) * kStops[i][k] + f * kStops[i + 1][k]);
  return c;
}

namespace {

std::vector<float> luminance_errors(const cook::RgbImage& image, const cook::RgbImage& reference) {
  std::vector<float> err(image.pixels.size());
  for (std::size_t i = 0; i < err.size(); ++i) {
    const float e = std::abs(luminance(image.pixels[i]) - luminance(reference.pixels[i]));
    err[i] = std::isfinite(e) ? e : INFINITY;
  }
  return err;
}

// The 99th percentile of the finite errors, not the largest: a light's silhouette or one
// firefly of the reference would otherwise take the whole scale and paint everything else dark
// blue. The largest where that is 0.
float percentile_scale(std::vector<float> err) {
  std::erase_if(err, [](float e) { return !std::isfinite(e); });
  if (err.empty()) return 0.0f;
  const float largest = *std::max_element(err.begin(), err.end());
  const auto at = std::min(err.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(err.size())));
  std::nth_element(err.begin(), err.begin() + static_cast<std::ptrdiff_t>(at), err.end());
  return err[at] > 0.0f ? err[at] : largest;
}

} // namespace

float automatic_heat_scale(const cook::RgbImage& image, const cook::RgbImage& reference) {
  require_same_size(image, reference, "automatic_heat_scale");
  return percentile_scale(luminance_errors(image, reference));
}

HeatMap heat_map(const cook::RgbImage& image, const cook::RgbImage& reference, float scale) {
  require_same_size(image, reference, "heat_map");
  HeatMap h;
  const std::vector<float> err = luminance_errors(image, reference);
  for (float e : err)
    if (std::isfinite(e)) h.max_error = std::max(h.max_error, e);
  h.scale = scale > 0.0f ? scale : percentile_scale(err);
  h.image = {image.width, image.height, std::vector<glm::vec3>(err.size())};
  for (std::size_t i = 0; i < err.size(); ++i) h.image.pixels[i] = heat_colour(h.scale > 0.0f ? err[i] / h.scale : 0.0f);
  return h;
}

cook::RgbImage wipe(const cook::RgbImage& left, const cook::RgbImage& right, float x) {
  require_same_size(left, right, "wipe");
  if (!(x >= 0.0f && x <= 1.0f)) throw std::invalid_argument(fmt::format("wipe position {} is outside [0, 1]", x));
  cook::RgbImage out = left;
  const int split = static_cast<int>(std::lround(x * static_cast<float>(left.width)));
  for (int y = 0; y < left.height; ++y)
    for (int col = split; col < left.width; ++col) out.at(col, y) = right.at(col, y);
  if (split > 0 && split < left.width)
    for (int y = 0; y < left.height; ++y) out.at(split, y) = glm::vec3(1.0f);
  return out;
}

Percentiles percentiles(std::span<const double> samples) {
  Percentiles p;
  p.count = samples.size();
  if (samples.empty()) return p;
  std::vector<double> s(samples.begin(), samples.end());
  std::sort(s.begin(), s.end());
  auto rank = [&](double q) { // nearest rank: the ceil(q n)-th smallest
    const auto r = static_cast<std::size_t>(std::ceil(q * static_cast<double>(s.size())));
    return s[std::clamp<std::size_t>(r, 1, s.size()) - 1];
  };
  p.p50 = rank(0.50);
  p.p95 = rank(0.95);
  p.p99 = rank(0.99);
  p.max = s.back();
  return p;
}

} // namespace slf::editor
