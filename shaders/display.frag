// SPDX-License-Identifier: Apache-2.0
// Linear radiance to the screen: 2^exposure, then the sRGB transfer function, clamped (the
// same mapping as slf-render's and slf-view's PNG screenshots).
#version 450 core
in vec2 v_uv;
layout(binding = 0) uniform sampler2D slf_radiance;
uniform float slf_exposure;
layout(location = 0) out vec4 frag_color;

float slf_srgb(float x) {
  x = clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

void main() {
  vec3 c = texture(slf_radiance, v_uv).rgb * exp2(slf_exposure);
  frag_color = vec4(slf_srgb(c.r), slf_srgb(c.g), slf_srgb(c.b), 1.0);
}
