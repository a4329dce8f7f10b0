// SPDX-License-Identifier: Apache-2.0
// Linear YCbCr -> linear RGB with BT.709's luma weights: the GLSL twin of
// runtime/include/slf/math/ycbcr.h (no offsets, no gamma: the planes are signed radiance).
#ifndef SLF_YCBCR_GLSL
#define SLF_YCBCR_GLSL

const float SLF_LUMA_R = 0.2126;
const float SLF_LUMA_G = 0.7152;
const float SLF_LUMA_B = 0.0722;

vec3 slf_ycbcr_to_rgb(vec3 ycc) {
  float r = ycc.x + 2.0 * (1.0 - SLF_LUMA_R) * ycc.z;
  float b = ycc.x + 2.0 * (1.0 - SLF_LUMA_B) * ycc.y;
  float g = (ycc.x - SLF_LUMA_R * r - SLF_LUMA_B * b) / SLF_LUMA_G;
  return vec3(r, g, b);
}

#endif
