// SPDX-License-Identifier: Apache-2.0
// K-SVD decode: the sparse sum of the cluster's atoms, H = sum_j x_j d_{a_j}, each atom an
// m2 x m1 texture layer filtered bilinearly. GLSL twin of runtime/src/decode/ksvd_decode.cpp.
#ifndef SLF_DECODE_KSVD_GLSL
#define SLF_DECODE_KSVD_GLSL

#include "decode/resources.glsl"

float slf_decode_ksvd(int p, uint i, vec2 cell) {
  ivec4 shape = slf_shape[p];
  uvec2 info = slf_info(p, i);
  uint base = (info.x & 0xFFFFu) * uint(shape.w);
  vec2 at = vec2(cell.y / float(shape.y), cell.x / float(shape.x));
  float sum = 0.0;
  uint count = slf_count(p, info.y);
  for (uint j = 0u; j < count; ++j) {
    uint index;
    float x = slf_coefficient_word(p, j, i, index).x;
    sum += x * slf_dict_a(p, vec3(at, float(base + index))).r;
  }
  return sum;
}

#endif
