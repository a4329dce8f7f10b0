// SPDX-License-Identifier: Apache-2.0
// The tangent frame of a surface point, the GLSL twin of runtime/src/math/tangent_frame.cpp:
// the bake defined every HRDF's directions in exactly this frame (docs/bake.md), from the
// interpolated normal and, where the primitive has UVs, the interpolated tangent (the glTF
// TANGENT the cooked glTF carries). Columns: t, b, n.
#ifndef SLF_FRAME_GLSL
#define SLF_FRAME_GLSL

// Duff et al. 2017's branchless orthonormal basis around n.
mat3 slf_frame_from_normal(vec3 normal) {
  vec3 n = normalize(normal);
  float sgn = n.z >= 0.0 ? 1.0 : -1.0; // copysign(1, n.z), with +0 -> +1 as std::copysign
  float a = -1.0 / (sgn + n.z);
  float b = n.x * n.y * a;
  vec3 t = vec3(1.0 + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
  vec3 bt = vec3(b, sgn + n.y * n.y * a, -n.y);
  return mat3(t, bt, n);
}

// Gram-Schmidt of the tangent against n, the bitangent's handedness from tangent.w; the
// normal-only frame where the tangent is (near) parallel to n or zero.
mat3 slf_frame_from_normal_tangent(vec3 normal, vec4 tangent) {
  vec3 n = normalize(normal);
  vec3 t0 = tangent.xyz;
  vec3 t1 = t0 - n * dot(n, t0);
  float len = length(t1);
  if (!(len > 1e-6 * max(length(t0), 1e-30))) return slf_frame_from_normal(n);
  vec3 t = t1 / len;
  vec3 b = cross(n, t) * (tangent.w < 0.0 ? -1.0 : 1.0);
  return mat3(t, b, n);
}

// World direction -> the frame's local coordinates (x along t, y along b, z along n).
vec3 slf_to_local(mat3 frame, vec3 w) { return vec3(dot(w, frame[0]), dot(w, frame[1]), dot(w, frame[2])); }

#endif
