// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/render/image_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace slf::cook {

double image_psnr(const RgbImage& image, const RgbImage& reference) {
  if (image.width != reference.width || image.height != reference.height || image.pixels.size() != reference.pixels.size())
    throw std::invalid_argument(fmt::format("image PSNR: the image is {}x{}, the reference {}x{}", image.width, image.height,
                                            reference.width, reference.height));
  double peak = 0.0, sum = 0.0;
  for (const glm::vec3& p : reference.pixels) peak = std::max({peak, double(p.x), double(p.y), double(p.z)});
  if (!(peak > 0.0)) throw std::invalid_argument("image PSNR: the reference is black (no peak)");
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const glm::dvec3 d = glm::dvec3(image.pixels[i]) - glm::dvec3(reference.pixels[i]);
    sum += d.x * d.x + d.y * d.y + d.z * d.z;
  }
  const double mse = sum / (3.0 * static_cast<double>(image.pixels.size()));
  return mse > 0.0 ? 10.0 * std::log10(peak * peak / mse) : std::numeric_limits<double>::infinity();
}

RgbImage box_filter(const RgbImage& fine, int n) {
  if (n < 1 || fine.width % n != 0 || fine.height % n != 0)
    throw std::invalid_argument(fmt::format("box filter: {}x{} is not a multiple of {}", fine.width, fine.height, n));
  RgbImage out;
  out.width = fine.width / n;
  out.height = fine.height / n;
  out.pixels.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height), glm::vec3(0.0f));
  const double scale = 1.0 / (static_cast<double>(n) * n);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      glm::dvec3 sum(0.0);
      for (int dy = 0; dy < n; ++dy)
        for (int dx = 0; dx < n; ++dx) sum += glm::dvec3(fine.at(x * n + dx, y * n + dy));
      out.at(x, y) = glm::vec3(sum * scale);
    }
  return out;
}

RgbImage side_by_side(std::span<const RgbImage> images, int gap) {
  RgbImage out;
  if (images.empty()) return out;
  const int w = images.front().width, h = images.front().height;
  for (const RgbImage& i : images)
    if (i.width != w || i.height != h)
      throw std::invalid_argument(fmt::format("side by side: a {}x{} image among {}x{} ones", i.width, i.height, w, h));
  const int n = static_cast<int>(images.size());
  out.width = n * w + (n - 1) * gap;
  out.height = h;
  out.pixels.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(h), glm::vec3(0.0f));
  for (int k = 0; k < n; ++k)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) out.at(k * (w + gap) + x, y) = images[static_cast<std::size_t>(k)].at(x, y);
  return out;
}

} // namespace slf::cook
