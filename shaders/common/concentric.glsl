// SPDX-License-Identifier: Apache-2.0
// The concentric map (Shirley & Chiu 1997) and its equal-area lift to the hemisphere: the
// GLSL twin of runtime/src/math/concentric_map.cpp, line for line, so that the shaders find
// the same HRDF cell for a direction as the cooker did (tests/runtime/gl compare them).
#ifndef SLF_CONCENTRIC_GLSL
#define SLF_CONCENTRIC_GLSL

const float SLF_QUARTER_PI = 0.78539816339744830962;
const float SLF_PI = 3.14159265358979323846;

// Unit disk -> unit square; the inverse of square_to_disk.
vec2 slf_disk_to_square(vec2 d) {
  float r = min(length(d), 1.0);
  if (r == 0.0) return vec2(0.5);
  float phi = atan(d.y, d.x);
  if (phi < -SLF_QUARTER_PI) phi += 2.0 * SLF_PI;
  float a, b;
  if (phi < SLF_QUARTER_PI) {
    a = r;
    b = phi * a / SLF_QUARTER_PI;
  } else if (phi < 3.0 * SLF_QUARTER_PI) {
    b = r;
    a = -(phi - 2.0 * SLF_QUARTER_PI) * b / SLF_QUARTER_PI;
  } else if (phi < 5.0 * SLF_QUARTER_PI) {
    a = -r;
    b = (phi - SLF_PI) * a / SLF_QUARTER_PI;
  } else {
    b = -r;
    a = -(phi - 6.0 * SLF_QUARTER_PI) * b / SLF_QUARTER_PI;
  }
  return clamp(0.5 * (vec2(a, b) + 1.0), 0.0, 1.0);
}

// Upper hemisphere (tangent frame, z along the normal) -> unit square: the point of the HRDF's
// m1 x m2 cell grid that w falls on. z < 0 is reflected, as in the C++.
vec2 slf_hemisphere_to_square(vec3 w) {
  float len = length(w);
  if (!(len > 0.0)) return vec2(0.5);
  w /= len;
  float z = clamp(abs(w.z), 0.0, 1.0);
  float s = 1.0 / sqrt(1.0 + z);
  return slf_disk_to_square(w.xy * s);
}

// Unit square -> disk -> hemisphere (for tests and debug views).
vec2 slf_square_to_disk(vec2 u) {
  float a = 2.0 * clamp(u.x, 0.0, 1.0) - 1.0;
  float b = 2.0 * clamp(u.y, 0.0, 1.0) - 1.0;
  if (a == 0.0 && b == 0.0) return vec2(0.0);
  float r, phi;
  if (abs(a) > abs(b)) {
    r = a;
    phi = SLF_QUARTER_PI * (b / a);
  } else {
    r = b;
    phi = 2.0 * SLF_QUARTER_PI - SLF_QUARTER_PI * (a / b);
  }
  return vec2(r * cos(phi), r * sin(phi));
}

vec3 slf_square_to_hemisphere(vec2 u) {
  vec2 d = slf_square_to_disk(u);
  float r2 = min(dot(d, d), 1.0);
  float s = sqrt(2.0 - r2);
  return normalize(vec3(d * s, 1.0 - r2));
}

#endif
