// SPDX-License-Identifier: Apache-2.0
// The resources of one object's surface light field as the shaders see them (slf_layout.h):
// per plane its HRDF info and coefficient layers (SSBOs) and its dictionary textures, and the
// object's uniform block. Included by every decode include; the method is a compile-time
// choice (SLF_METHOD), so a program decodes one method.
#ifndef SLF_RESOURCES_GLSL
#define SLF_RESOURCES_GLSL

#include "slf_layout.h"

#ifndef SLF_METHOD
#error "define SLF_METHOD (SLF_METHOD_CEOB, SLF_METHOD_CPCA, SLF_METHOD_SH or SLF_METHOD_KSVD)"
#endif

layout(std430, binding = SLF_BINDING_INFO_Y) readonly buffer SlfInfoY { uvec2 slf_info_y[]; };
layout(std430, binding = SLF_BINDING_INFO_CB) readonly buffer SlfInfoCb { uvec2 slf_info_cb[]; };
layout(std430, binding = SLF_BINDING_INFO_CR) readonly buffer SlfInfoCr { uvec2 slf_info_cr[]; };
layout(std430, binding = SLF_BINDING_COEFF_Y) readonly buffer SlfCoeffY { uint slf_coeff_y[]; };
layout(std430, binding = SLF_BINDING_COEFF_CB) readonly buffer SlfCoeffCb { uint slf_coeff_cb[]; };
layout(std430, binding = SLF_BINDING_COEFF_CR) readonly buffer SlfCoeffCr { uint slf_coeff_cr[]; };

layout(binding = SLF_UNIT_DICT_A_Y) uniform sampler2DArray slf_dict_a_y;
layout(binding = SLF_UNIT_DICT_A_CB) uniform sampler2DArray slf_dict_a_cb;
layout(binding = SLF_UNIT_DICT_A_CR) uniform sampler2DArray slf_dict_a_cr;
layout(binding = SLF_UNIT_DICT_B_Y) uniform sampler2DArray slf_dict_b_y;
layout(binding = SLF_UNIT_DICT_B_CB) uniform sampler2DArray slf_dict_b_cb;
layout(binding = SLF_UNIT_DICT_B_CR) uniform sampler2DArray slf_dict_b_cr;

// Per plane p: shape = (m1, m2, subsample, atoms) at the encoded resolution; counts = (n,
// layers resident, coefficient cap of the LOD level, clusters).
layout(std140, binding = SLF_UBO_OBJECT) uniform SlfObject {
  ivec4 slf_shape[3];
  ivec4 slf_counts[3];
  ivec4 slf_object; // (method, placement kind, lookup width, lookup height)
};

uvec2 slf_info(int p, uint i) { return p == 0 ? slf_info_y[i] : p == 1 ? slf_info_cb[i] : slf_info_cr[i]; }

// Coefficient j of HRDF i: (index, value).
vec2 slf_coefficient_word(int p, uint j, uint i, out uint index) {
  uint at = j * uint(slf_counts[p].x) + i;
  uint w = p == 0 ? slf_coeff_y[at] : p == 1 ? slf_coeff_cb[at] : slf_coeff_cr[at];
  index = w & 0xFFFFu;
  return unpackHalf2x16(w >> 16u);
}

// How many coefficients of HRDF i this frame decodes: its own count, at most what is resident
// and what the LOD level keeps.
uint slf_count(int p, uint stored) { return min(stored, uint(min(slf_counts[p].y, slf_counts[p].z))); }

vec4 slf_dict_a(int p, vec3 c) {
  return p == 0 ? texture(slf_dict_a_y, c) : p == 1 ? texture(slf_dict_a_cb, c) : texture(slf_dict_a_cr, c);
}
vec4 slf_dict_b(int p, vec3 c) {
  return p == 0 ? texture(slf_dict_b_y, c) : p == 1 ? texture(slf_dict_b_cb, c) : texture(slf_dict_b_cr, c);
}

#endif
