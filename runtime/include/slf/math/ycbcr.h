// SPDX-License-Identifier: Apache-2.0
// Linear RGB <-> linear YCbCr (ITU-R BT.709 primaries' luma weights, no offsets and no
// gamma: the planes hold signed linear radiance so that compression error in Y is error in
// luminance). The paper compresses each plane separately (Section 1).
#pragma once

#include <glm/vec3.hpp>

namespace slf {

inline constexpr float kLumaR = 0.2126f;
inline constexpr float kLumaG = 0.7152f;
inline constexpr float kLumaB = 0.0722f;

constexpr glm::vec3 rgb_to_ycbcr(glm::vec3 rgb) {
  const float y = kLumaR * rgb.x + kLumaG * rgb.y + kLumaB * rgb.z;
  return {y, (rgb.z - y) / (2.0f * (1.0f - kLumaB)), (rgb.x - y) / (2.0f * (1.0f - kLumaR))};
}

constexpr glm::vec3 ycbcr_to_rgb(glm::vec3 ycc) {
  const float r = ycc.x + 2.0f * (1.0f - kLumaR) * ycc.z;
  const float b = ycc.x + 2.0f * (1.0f - kLumaB) * ycc.y;
  const float g = (ycc.x - kLumaR * r - kLumaB * b) / kLumaG;
  return {r, g, b};
}

} // namespace slf
