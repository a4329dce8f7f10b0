// SPDX-License-Identifier: Apache-2.0
// The dispatch: one object's surface light field at a direction, per plane and as linear RGB.
// The method is chosen at compile time (SLF_METHOD, slf_layout.h) so a material program holds
// one method's code only; implementations stay in their own files (STYLE.md 11).
#ifndef SLF_DECODE_GLSL
#define SLF_DECODE_GLSL

#include "common/concentric.glsl"
#include "common/ycbcr.glsl"
#include "decode/resources.glsl"

#if SLF_METHOD == SLF_METHOD_CEOB
#include "decode/ceob.glsl"
#elif SLF_METHOD == SLF_METHOD_CPCA
#include "decode/cpca.glsl"
#elif SLF_METHOD == SLF_METHOD_SH
#include "decode/sh.glsl"
#elif SLF_METHOD == SLF_METHOD_KSVD
#include "decode/ksvd.glsl"
#else
#error "unknown SLF_METHOD"
#endif

// Plane p of HRDF i at the tangent-frame direction w (z along the normal), whose point on the
// unit square is `square` (slf_hemisphere_to_square(w)).
float slf_decode_plane(int p, uint i, vec2 square, vec3 w) {
#if SLF_METHOD == SLF_METHOD_SH
  return slf_decode_sh(p, i, w);
#else
  vec2 cell = square * vec2(slf_shape[p].xy);
#if SLF_METHOD == SLF_METHOD_CEOB
  return slf_decode_ceob(p, i, cell);
#elif SLF_METHOD == SLF_METHOD_CPCA
  return slf_decode_cpca(p, i, cell);
#else
  return slf_decode_ksvd(p, i, cell);
#endif
#endif
}

// The outgoing radiance of HRDF i towards w, in linear RGB.
vec3 slf_decode_rgb(uint i, vec3 w) {
  vec2 square = slf_hemisphere_to_square(w);
  return slf_ycbcr_to_rgb(vec3(slf_decode_plane(0, i, square, w), slf_decode_plane(1, i, square, w),
                               slf_decode_plane(2, i, square, w)));
}

#endif
