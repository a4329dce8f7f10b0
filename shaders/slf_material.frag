// SPDX-License-Identifier: Apache-2.0
// The glTF material with a surface light field: fragment stage. The outgoing radiance towards
// the eye is decoded from the object's HRDFs (decode/decode.glsl): the view direction in the
// surface's tangent frame, exactly as the bake defined it (common/frame.glsl), selects the
// point on each HRDF's direction grid. Texel placement finds the HRDF through the object's
// sample lookup (nearest texel, or the four nearest bilinearly); vertex placement decodes the
// triangle's three vertex HRDFs and blends them barycentrically. The SLF radiance is the whole
// outgoing radiance (emission included); objects without an SLF use the glTF fallback. Output
// is linear radiance (no tone mapping).
#version 450 core
#include "common/frame.glsl"
#include "decode/decode.glsl"

in vec3 v_position;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_lightmap_uv;
in vec2 v_base_uv;
flat in ivec3 v_hrdf;
in vec3 v_bary;

layout(binding = SLF_UNIT_LOOKUP) uniform isampler2D slf_lookup;
layout(binding = SLF_UNIT_BASE_COLOR) uniform sampler2D slf_base_color_texture;

uniform vec3 slf_eye;
uniform bool slf_has_tangent;
uniform bool slf_has_slf;          // false: the glTF fallback
uniform int slf_texel_mode;        // SLF_TEXEL_NEAREST or SLF_TEXEL_BILINEAR
uniform int slf_debug_view;        // SLF_VIEW_*
uniform int slf_lod_level;         // for the LOD debug view
uniform vec4 slf_base_color;       // glTF fallback: baseColorFactor
uniform bool slf_has_base_texture;
uniform vec3 slf_emission;         // glTF fallback: emissive * strength

layout(location = 0) out vec4 frag_color;

vec3 slf_palette(uint k) {
  uint h = k * 2654435761u;
  return vec3(float(h & 255u), float((h >> 8u) & 255u), float((h >> 16u) & 255u)) / 255.0;
}

vec3 slf_heat(float x) { // 0 blue .. 1 red
  x = clamp(x, 0.0, 1.0);
  return clamp(vec3(1.5 - abs(4.0 * x - 3.0), 1.5 - abs(4.0 * x - 2.0), 1.5 - abs(4.0 * x - 1.0)), 0.0, 1.0);
}

vec3 slf_debug(uint i) {
  uvec2 info = slf_info(0, i);
  if (slf_debug_view == SLF_VIEW_CLUSTER) return slf_palette(info.x & 0xFFFFu);
  if (slf_debug_view == SLF_VIEW_COEFFICIENTS) return slf_heat(float(slf_count(0, info.y)) / 32.0);
  if (slf_debug_view == SLF_VIEW_LOD) return slf_palette(uint(slf_lod_level) + 7u);
  // residency: the fraction of the plane's layers that are on the GPU
  return slf_heat(float(slf_counts[0].y) / max(float(slf_shape[0].w > 0 ? slf_counts[0].z : 1), 1.0));
}

vec3 slf_hrdf_radiance(int i, vec3 w) {
  return slf_debug_view == SLF_VIEW_RADIANCE ? slf_decode_rgb(uint(i), w) : slf_debug(uint(i));
}

vec3 slf_fallback(vec3 n) {
  vec4 base = slf_base_color;
  if (slf_has_base_texture) base *= texture(slf_base_color_texture, v_base_uv);
  vec3 l = normalize(slf_eye - v_position); // a headlight, for shape only
  return base.rgb * (0.15 + 0.85 * max(dot(n, l), 0.0)) + slf_emission;
}

void main() {
  vec3 n = normalize(v_normal);
  if (!slf_has_slf) {
    frag_color = vec4(slf_fallback(n), 1.0);
    return;
  }
  mat3 frame = slf_has_tangent ? slf_frame_from_normal_tangent(v_normal, v_tangent) : slf_frame_from_normal(v_normal);
  vec3 w = slf_to_local(frame, normalize(slf_eye - v_position));
  // Up to four (HRDF, weight) pairs, then one decode loop: a single call site keeps the
  // program small (every decode is inlined, three planes each).
  int hrdf[4] = int[4](-1, -1, -1, -1);
  float weight[4] = float[4](0.0, 0.0, 0.0, 0.0);
  if (slf_object.y == 1) { // vertex placement: the triangle's three vertex HRDFs, barycentrically
    for (int k = 0; k < 3; ++k) {
      hrdf[k] = v_hrdf[k];
      weight[k] = v_bary[k];
    }
  } else { // texel grid
    ivec2 size = slf_object.zw;
    vec2 t = v_lightmap_uv * vec2(size);
    if (slf_texel_mode == SLF_TEXEL_NEAREST) {
      ivec2 texel = clamp(ivec2(floor(t)), ivec2(0), size - 1);
      hrdf[0] = texelFetch(slf_lookup, texel, 0).r;
      // A texel the placement's dilation did not reach (a chart's rim under rasterisation's
      // own rounding): the nearest covered neighbour of the 3 x 3 around it.
      for (int k = 0; hrdf[0] < 0 && k < 9; ++k)
        hrdf[0] = texelFetch(slf_lookup, clamp(texel + ivec2(k % 3 - 1, k / 3 - 1), ivec2(0), size - 1), 0).r;
      weight[0] = 1.0;
    } else { // the four nearest texels, bilinearly
      vec2 c = t - 0.5;
      ivec2 base = ivec2(floor(c));
      vec2 f = c - vec2(base);
      for (int k = 0; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        hrdf[k] = texelFetch(slf_lookup, clamp(base + o, ivec2(0), size - 1), 0).r;
        weight[k] = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y);
      }
    }
  }
  vec3 radiance = vec3(0.0);
  float total = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (hrdf[k] < 0 || weight[k] <= 0.0) continue; // uncovered texels and vertices do not count
    radiance += weight[k] * slf_hrdf_radiance(hrdf[k], w);
    total += weight[k];
  }
  radiance /= max(total, 1e-6);
  frag_color = vec4(radiance, 1.0);
}
