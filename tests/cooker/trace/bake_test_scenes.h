// SPDX-License-Identifier: Apache-2.0
// Small scenes built in code for the bake tests: quads, boxes and materials, with the
// invariants scene.h promises (world space, unit normals, indices in range).
#pragma once

#include <string>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "slf/cook/import/scene.h"

namespace slf::cook::test {

// A parallelogram corner + s eu + t ev (s, t in [0, 1]), facing normalize(cross(eu, ev)),
// with TEXCOORD_0 = (s, t).
inline Primitive make_quad(glm::vec3 corner, glm::vec3 eu, glm::vec3 ev, int material) {
  Primitive p;
  p.name = "quad";
  const glm::vec3 n = glm::normalize(glm::cross(eu, ev));
  p.positions = {corner, corner + eu, corner + eu + ev, corner + ev};
  p.normals = {n, n, n, n};
  p.texcoord0 = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = material;
  return p;
}

// The six faces of the box [lo, hi], flat-shaded, all facing inwards (a closed enclosure).
inline Primitive make_inward_box(glm::vec3 lo, glm::vec3 hi, int material) {
  Primitive box;
  box.name = "inward box";
  box.material = material;
  const glm::vec3 d = hi - lo;
  const auto add = [&](glm::vec3 corner, glm::vec3 eu, glm::vec3 ev) {
    const Primitive q = make_quad(corner, eu, ev, material);
    const auto base = static_cast<std::uint32_t>(box.positions.size());
    box.positions.insert(box.positions.end(), q.positions.begin(), q.positions.end());
    box.normals.insert(box.normals.end(), q.normals.begin(), q.normals.end());
    box.texcoord0.insert(box.texcoord0.end(), q.texcoord0.begin(), q.texcoord0.end());
    for (std::uint32_t i : q.indices) box.indices.push_back(base + i);
  };
  const glm::vec3 ex(d.x, 0, 0), ey(0, d.y, 0), ez(0, 0, d.z);
  add(lo, ex, ey);           // z = lo.z, facing +z
  add(lo + ez, ey, ex);      // z = hi.z, facing -z
  add(lo, ez, ex);           // y = lo.y, facing +y
  add(lo + ey, ex, ez);      // y = hi.y, facing -y
  add(lo, ey, ez);           // x = lo.x, facing +x
  add(lo + ex, ez, ey);      // x = hi.x, facing -x
  return box;
}

// The same surface facing the other way (winding and normals reversed).
inline Primitive flipped(Primitive p) {
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) std::swap(p.indices[t + 1], p.indices[t + 2]);
  for (glm::vec3& n : p.normals) n = -n;
  return p;
}

// A pure Lambert material (KHR_materials_specular weight 0, so no specular layer).
inline Material lambert_material(glm::vec3 rho, glm::vec3 emission = glm::vec3(0.0f)) {
  Material m;
  m.name = "lambert";
  m.base_color_factor = glm::vec4(rho, 1.0f);
  m.metallic_factor = 0.0f;
  m.roughness_factor = 1.0f;
  m.specular_factor = 0.0f;
  m.emissive_factor = emission;
  return m;
}

// Appends a mesh of one primitive; registers it as an area light when its material emits.
inline void add_mesh(Scene& scene, Primitive prim, std::string name) {
  Mesh mesh;
  mesh.name = std::move(name);
  prim.name = mesh.name + " primitive 0";
  const Material& m = scene.materials.at(static_cast<std::size_t>(prim.material));
  prim.area_light = m.emissive();
  float area = 0.0f;
  for (std::size_t t = 0; t < prim.triangle_count(); ++t) {
    const glm::vec3 p0 = prim.positions[prim.indices[3 * t]], p1 = prim.positions[prim.indices[3 * t + 1]],
                    p2 = prim.positions[prim.indices[3 * t + 2]];
    area += 0.5f * glm::length(glm::cross(p1 - p0, p2 - p0));
  }
  const bool emits = prim.area_light;
  mesh.primitives.push_back(std::move(prim));
  scene.meshes.push_back(std::move(mesh));
  if (emits) {
    AreaLight light;
    light.mesh = static_cast<int>(scene.meshes.size()) - 1;
    light.primitive = 0;
    light.emission = m.emission();
    light.area = area;
    scene.area_lights.push_back(light);
  }
}

} // namespace slf::cook::test
