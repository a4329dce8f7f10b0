// SPDX-License-Identifier: Apache-2.0
// SH decode: the real spherical-harmonic series of the HRDF's coefficients, evaluated at the
// direction itself (not a cell), Sloan et al. 2003. The basis is runtime/src/math/sh_basis.cpp's
// (orthonormal real SH, no Condon-Shortley phase), by the same recurrences, band by band; the
// normalisation K_l^m comes from the host as a table (SlfSh).
#ifndef SLF_DECODE_SH_GLSL
#define SLF_DECODE_SH_GLSL

#include "decode/resources.glsl"

layout(std140, binding = SLF_UBO_SH) uniform SlfSh {
  vec4 slf_sh_k[64]; // K_l^m at l * 16 + m, four to a vec4
};

float slf_sh_norm(int l, int m) {
  int at = l * 16 + m;
  return slf_sh_k[at >> 2][at & 3];
}

// `w` is the direction in the tangent frame (unit, z along the normal).
float slf_decode_sh(int p, uint i, vec3 w) {
  uvec2 info = slf_info(p, i);
  uint count = slf_count(p, info.y);
  if (count == 0u) return 0.0;
  float z = clamp(w.z, -1.0, 1.0);
  float st = sqrt(max(0.0, 1.0 - z * z));
  float rho = length(w.xy);
  float c1 = rho > 0.0 ? w.x / rho : 1.0, s1 = rho > 0.0 ? w.y / rho : 0.0;
  // Loops bounded by the bands this HRDF needs, not by the constant maximum: a compiler then
  // cannot unroll them 16-fold (llvmpipe took 13 s to compile the unrolled form).
  int bands = min(int(ceil(sqrt(float(count)))), SLF_SH_MAX_BAND + 1);
  float cm[SLF_SH_MAX_BAND + 1], sm[SLF_SH_MAX_BAND + 1];
  cm[0] = 1.0;
  sm[0] = 0.0;
  for (int m = 1; m < bands; ++m) {
    cm[m] = cm[m - 1] * c1 - sm[m - 1] * s1;
    sm[m] = sm[m - 1] * c1 + cm[m - 1] * s1;
  }
  // P_l^m(z) for the band being summed (pl) and the two before it (p1, p2).
  float pl[SLF_SH_MAX_BAND + 1], p1[SLF_SH_MAX_BAND + 1], p2[SLF_SH_MAX_BAND + 1];
  for (int m = 0; m < bands; ++m) pl[m] = p1[m] = p2[m] = 0.0;
  const float sqrt2 = 1.41421356237309504880;
  float sum = 0.0;
  uint j = 0u;
  for (int l = 0; l < bands; ++l) {
    for (int m = 0; m <= l; ++m) {
      if (m == l) pl[m] = l == 0 ? 1.0 : p1[l - 1] * float(2 * l - 1) * st;
      else if (m == l - 1) pl[m] = z * float(2 * m + 1) * p1[m];
      else pl[m] = (float(2 * l - 1) * z * p1[m] - float(l + m - 1) * p2[m]) / float(l - m);
    }
    for (int m = -l; m <= l && j < count; ++m, ++j) {
      uint index;
      float c = slf_coefficient_word(p, j, i, index).x; // band order: index j
      int a = abs(m);
      float y = m == 0 ? slf_sh_norm(l, 0) * pl[0]
                       : sqrt2 * slf_sh_norm(l, a) * (m > 0 ? cm[a] : sm[a]) * pl[a];
      sum += c * y;
    }
    for (int m = 0; m <= l; ++m) {
      p2[m] = p1[m];
      p1[m] = pl[m];
    }
  }
  return sum;
}

#endif
