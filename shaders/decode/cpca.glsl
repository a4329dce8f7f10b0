// SPDX-License-Identifier: Apache-2.0
// CPCA decode, the paper's Eq. 3: H = mu + sum_j c_j V_j with the HRDF's cluster's mean and
// components, each an m2 x m1 texture layer filtered bilinearly. GLSL twin of
// runtime/src/decode/cpca_decode.cpp.
#ifndef SLF_DECODE_CPCA_GLSL
#define SLF_DECODE_CPCA_GLSL

#include "decode/resources.glsl"

float slf_decode_cpca(int p, uint i, vec2 cell) {
  ivec4 shape = slf_shape[p];
  uvec2 info = slf_info(p, i);
  uint cluster = info.x & 0xFFFFu;
  vec2 at = vec2(cell.y / float(shape.y), cell.x / float(shape.x)); // x along xi2, y along xi1
  float sum = slf_dict_a(p, vec3(at, float(cluster))).r;
  uint count = slf_count(p, info.y);
  for (uint j = 0u; j < count; ++j) {
    uint index;
    float c = slf_coefficient_word(p, j, i, index).x;
    sum += c * slf_dict_b(p, vec3(at, float(cluster * uint(shape.w) + index))).r;
  }
  return sum;
}

#endif
