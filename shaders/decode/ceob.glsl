// SPDX-License-Identifier: Apache-2.0
// CEOB decode, the paper's Eq. 4: H(xi1, xi2) = mu(xi1, xi2) + sum_j s_j U(xi1, r_j) V(xi2, c_j)
// with the exemplar pair and the mean of the HRDF's cluster (the mean is zero where the codec
// kept none; docs/codecs.md, "Cluster means"). The U and V rows are texture rows filtered linearly
// along the direction axis, so interpolating between cells (bilinear in the HRDF) costs
// nothing more than the nearest cell (DESIGN.md, "Insights"). GLSL twin of
// runtime/src/decode/ceob_decode.cpp.
#ifndef SLF_DECODE_CEOB_GLSL
#define SLF_DECODE_CEOB_GLSL

#include "decode/resources.glsl"

// `cell` is the continuous position on the plane's m1 x m2 grid: cell (a, b) spans [a, a+1) x
// [b, b+1), its centre at (a + 0.5, b + 0.5) decodes exactly H(a, b).
float slf_decode_ceob(int p, uint i, vec2 cell) {
  ivec4 shape = slf_shape[p];
  uvec2 info = slf_info(p, i);
  uint cluster = info.x & 0xFFFFu;
  float layer = float(cluster * uint(shape.w) + (info.x >> 16u));
  vec2 m = vec2(shape.xy);
  // Texture A is max(m1, m2) texels wide: U in its first m1 columns, a mean in its first m2
  // (gpu_object.cpp).
  float width = max(m.x, m.y);
  float y_u = cell.x / m.x, y_v = cell.y / m.y;
  float mean_layer = float(uint(slf_counts[p].w) * uint(shape.w) + cluster);
  float sum = slf_dict_a(p, vec3(cell.y / width, y_u, mean_layer)).r;
  uint count = slf_count(p, info.y);
  for (uint j = 0u; j < count; ++j) {
    uint index;
    float s = slf_coefficient_word(p, j, i, index).x;
    float r = float(index >> SLF_CEOB_ROW_SHIFT), c = float(index & uint(SLF_CEOB_COL_MASK));
    float u = slf_dict_a(p, vec3((r + 0.5) / width, y_u, layer)).r;
    float v = slf_dict_b(p, vec3((c + 0.5) / m.y, y_v, layer)).r;
    sum += s * u * v;
  }
  return sum;
}

#endif
