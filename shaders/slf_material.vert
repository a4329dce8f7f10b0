// SPDX-License-Identifier: Apache-2.0
// The glTF material with a surface light field: vertex stage. Geometry is in world space (the
// cooked scene's meshes, placed as the bake placed them); the frame attributes are the ones
// the bake used (normal, and TANGENT where the primitive has UVs).
#version 450 core

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_tangent;   // w = 0 where the primitive has no tangents
layout(location = 3) in vec2 a_uv0;         // TEXCOORD_0 (the glTF fallback's base colour)
layout(location = 4) in vec2 a_uv1;         // TEXCOORD_1
layout(location = 5) in ivec3 a_hrdf;       // vertex placement: the triangle's three HRDFs
layout(location = 6) in vec3 a_bary;        // vertex placement: this corner's barycentric

uniform mat4 slf_view_proj;
uniform int slf_uv_set; // the UV set of the object's texel grid (Placement::uv_set)

out vec3 v_position;
out vec3 v_normal;
out vec4 v_tangent;
out vec2 v_lightmap_uv;
out vec2 v_base_uv;
flat out ivec3 v_hrdf;
out vec3 v_bary;

void main() {
  v_position = a_position;
  v_normal = a_normal;
  v_tangent = a_tangent;
  v_lightmap_uv = slf_uv_set == 1 ? a_uv1 : a_uv0;
  v_base_uv = a_uv0;
  v_hrdf = a_hrdf;
  v_bary = a_bary;
  gl_Position = slf_view_proj * vec4(a_position, 1.0);
}
