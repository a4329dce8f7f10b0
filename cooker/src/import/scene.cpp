// SPDX-License-Identifier: Apache-2.0
// Scene helpers (scene.h): texel fetch with exact sRGB decoding, texture sampling.
//
// based on: IEC 61966-2-1 (the sRGB transfer function); the glTF 2.0 specification, 3.8.4
// (samplers: wrap modes REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT; texel centres at half
// integers).
#include "slf/cook/import/scene.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace slf::cook {
namespace {

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

const std::array<float, 256>& srgb_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[static_cast<std::size_t>(i)] = srgb_to_linear(static_cast<float>(i) / 255.0f);
    return t;
  }();
  return table;
}

int wrap(int i, int n, Wrap mode) {
  switch (mode) {
  case Wrap::clamp_to_edge: return i < 0 ? 0 : (i >= n ? n - 1 : i);
  case Wrap::mirrored_repeat: {
    const int period = 2 * n;
    int m = i % period;
    if (m < 0) m += period;
    return m < n ? m : period - 1 - m;
  }
  case Wrap::repeat:
  default: {
    int m = i % n;
    return m < 0 ? m + n : m;
  }
  }
}

} // namespace

glm::vec4 Image::fetch(int x, int y, bool srgb) const {
  const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 4;
  const auto& lut = srgb_table();
  glm::vec4 v;
  for (int c = 0; c < 3; ++c)
    v[c] = srgb ? lut[rgba[at + static_cast<std::size_t>(c)]] : static_cast<float>(rgba[at + static_cast<std::size_t>(c)]) / 255.0f;
  v.w = static_cast<float>(rgba[at + 3]) / 255.0f;
  return v;
}

glm::vec4 sample(const std::vector<Image>& images, const TextureRef& ref, glm::vec2 uv) {
  if (!ref.present()) return glm::vec4(1.0f);
  const Image& img = images[static_cast<std::size_t>(ref.image)];
  // Texel space: texel i covers [i, i+1), its centre at i + 0.5. Large |uv| is wrapped in
  // double so that the integer conversion cannot overflow.
  const double x = static_cast<double>(uv.x) * img.width - 0.5;
  const double y = static_cast<double>(uv.y) * img.height - 0.5;
  if (!std::isfinite(x) || !std::isfinite(y)) return img.fetch(0, 0, ref.srgb);
  const double fx = std::floor(x), fy = std::floor(y);
  // Integer texel coordinate of `f` (already floored) with the wrap applied. Large values are
  // reduced in double first (clamped, or modulo 2n, a period of both repeat modes) so that the
  // conversion to int cannot overflow.
  const auto texel = [](double f, int offset, int n, Wrap mode) {
    const double g = mode == Wrap::clamp_to_edge ? std::clamp(f, -1.0, static_cast<double>(n)) : std::fmod(f, 2.0 * n);
    return wrap(static_cast<int>(g) + offset, n, mode);
  };
  if (ref.nearest) {
    const double nx = std::floor(static_cast<double>(uv.x) * img.width);
    const double ny = std::floor(static_cast<double>(uv.y) * img.height);
    return img.fetch(texel(nx, 0, img.width, ref.wrap_s), texel(ny, 0, img.height, ref.wrap_t), ref.srgb);
  }
  const float tx = static_cast<float>(x - fx), ty = static_cast<float>(y - fy);
  const int xa = texel(fx, 0, img.width, ref.wrap_s), xb = texel(fx, 1, img.width, ref.wrap_s);
  const int ya = texel(fy, 0, img.height, ref.wrap_t), yb = texel(fy, 1, img.height, ref.wrap_t);
  const glm::vec4 top = img.fetch(xa, ya, ref.srgb) * (1.0f - tx) + img.fetch(xb, ya, ref.srgb) * tx;
  const glm::vec4 bottom = img.fetch(xa, yb, ref.srgb) * (1.0f - tx) + img.fetch(xb, yb, ref.srgb) * tx;
  return top * (1.0f - ty) + bottom * ty;
}

bool Material::emissive() const {
  const glm::vec3 e = emission();
  return e.x > 0.0f || e.y > 0.0f || e.z > 0.0f;
}

bool Scene::has_light() const {
  return !lights.empty() || !area_lights.empty() || environment.kind != Environment::Kind::none;
}

} // namespace slf::cook
