// SPDX-License-Identifier: Apache-2.0
// GPU-vs-CPU decode (tests/runtime/gl/gpu_decode_test.cpp): each invocation decodes one plane
// of one HRDF at one point of the unit square, through exactly the material's decode includes,
// and writes the value for the test to compare with the C++ reference decoders.
#version 450 core
#include "decode/decode.glsl"

layout(local_size_x = 64) in;

// (HRDF, plane, square x, square y) per sample; the square point's direction is derived here.
layout(std430, binding = SLF_BINDING_TEST_IN) readonly buffer SlfTestIn { vec4 slf_samples[]; };
layout(std430, binding = SLF_BINDING_TEST_OUT) writeonly buffer SlfTestOut { float slf_values[]; };

uniform uint slf_sample_count;

void main() {
  uint k = gl_GlobalInvocationID.x;
  if (k >= slf_sample_count) return;
  vec4 s = slf_samples[k];
  vec2 square = s.zw;
  slf_values[k] = slf_decode_plane(int(s.y), uint(s.x), square, slf_square_to_hemisphere(square));
}
