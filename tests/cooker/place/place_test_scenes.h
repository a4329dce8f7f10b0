// SPDX-License-Identifier: Apache-2.0
// Scenes built by hand for the placement tests, and the helpers that read a SamplePoint back
// through the Scene the way the bake's EmbreeScene::point() does (barycentric interpolation).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "slf/cook/place/sample_points.h"
#include "slf/cook/import/scene.h"

namespace slf::cook::test {

// A primitive in the z = 0 plane with the given UVs (positions = uv0 where given, else a
// spread of points), unit +z normals and +x tangents.
inline Primitive flat_primitive(std::vector<glm::vec3> positions, std::vector<glm::vec2> uv0,
                                std::vector<glm::vec2> uv1, std::vector<std::uint32_t> indices) {
  Primitive p;
  p.name = "test primitive";
  p.positions = std::move(positions);
  p.normals.assign(p.positions.size(), glm::vec3(0, 0, 1));
  p.tangents.assign(p.positions.size(), glm::vec4(1, 0, 0, 1));
  p.texcoord0 = std::move(uv0);
  p.texcoord1 = std::move(uv1);
  p.indices = std::move(indices);
  return p;
}

inline std::vector<glm::vec3> lift(const std::vector<glm::vec2>& uv) {
  std::vector<glm::vec3> out;
  for (glm::vec2 c : uv) out.emplace_back(c.x, c.y, 0.0f);
  return out;
}

// The unit quad [0, 1]^2, two triangles sharing the diagonal, TEXCOORD_0 = (x, y).
inline Mesh unit_quad(const std::string& name = "Quad") {
  const std::vector<glm::vec2> uv{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  Mesh m;
  m.name = name;
  m.primitives.push_back(flat_primitive(lift(uv), uv, {}, {0, 1, 2, 0, 2, 3}));
  return m;
}

// A quad whose TEXCOORD_0 maps both triangles onto the same UV triangle (a mirrored or
// tiled texture) and whose TEXCOORD_1 is a clean lightmap layout.
inline Mesh overlapping_quad(bool with_uv1, const std::string& name = "Tiled") {
  const std::vector<glm::vec2> layout{{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
  const std::vector<glm::vec2> tiled{{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 0}, {1, 1}};
  Mesh m;
  m.name = name;
  m.primitives.push_back(flat_primitive(lift(layout), tiled,
                                        with_uv1 ? layout : std::vector<glm::vec2>{},
                                        {0, 1, 2, 3, 4, 5}));
  return m;
}

// A tetrahedron-like mesh with no UVs (and so no tangents), with varied normals.
inline Mesh no_uv_mesh(const std::string& name = "Bare") {
  Primitive p;
  p.name = "bare primitive";
  p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 5, 5}}; // vertex 4 unused
  p.normals = {{-0.57735f, -0.57735f, -0.57735f}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}};
  p.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  Mesh m;
  m.name = name;
  m.primitives.push_back(std::move(p));
  return m;
}

inline Scene scene_of(std::vector<Mesh> meshes) {
  Scene s;
  s.meshes = std::move(meshes);
  return s;
}

template <class T>
T interpolate(const std::vector<T>& a, const Primitive& p, const SamplePoint& sp) {
  const std::uint32_t* idx = &p.indices[3 * static_cast<std::size_t>(sp.triangle)];
  const float u = sp.barycentric.x, v = sp.barycentric.y;
  return a[idx[0]] * (1.0f - u - v) + a[idx[1]] * u + a[idx[2]] * v;
}

inline const Primitive& primitive_of(const Scene& s, const ObjectSamples& o,
                                     const SamplePoint& sp) {
  const Mesh& m = s.meshes[static_cast<std::size_t>(o.mesh)];
  return m.primitives[static_cast<std::size_t>(sp.primitive)];
}

inline glm::vec2 sample_uv(const Scene& s, const ObjectSamples& o, const SamplePoint& sp) {
  const Primitive& p = primitive_of(s, o, sp);
  return interpolate(o.uv_set == 0 ? p.texcoord0 : p.texcoord1, p, sp);
}

} // namespace slf::cook::test
