// SPDX-License-Identifier: Apache-2.0
// From a decoded glTF primitive (local space, any topology) to a scene Primitive (world-space
// triangle list with normals and tangents): topology conversion, node transform, winding fix
// for mirroring transforms, NaN/Inf triangle removal, normal and tangent generation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "slf/cook/import/gltf_import.h"
#include "slf/cook/import/scene.h"

namespace slf::cook::import {

// A primitive as decoded from the file: every array has positions.size() entries or is empty.
struct LocalPrimitive {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec4> tangents;
  std::vector<glm::vec2> texcoord0, texcoord1;
  std::vector<glm::vec4> colors;
  std::vector<std::uint32_t> triangles; // a triangle list, every index < positions.size()
  int tangent_texcoord = 0;             // the UV set tangents are generated from
  bool generated_tangents = false;      // `tangents` came from generate_local_tangents
};

// glTF primitive mode -> triangle list, per the spec's definitions (section 3.7.2.1):
// strips p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}, fans p_i = {v_{i+1}, v_{i+2}, v_0}.
// `indices` are the primitive's indices, or 0..n-1 when it has none. Sets `leftover` to the
// number of indices that form no whole triangle. Precondition: mode is 4, 5 or 6.
std::vector<std::uint32_t> triangulate(int mode, const std::vector<std::uint32_t>& indices, std::size_t& leftover);

struct BuildReport {
  std::size_t nonfinite_vertices = 0;
  std::size_t dropped_triangles = 0;
  std::size_t repaired = 0;         // normals, tangents or UVs replaced
  bool generated_normals = false;
  bool generated_tangents = false;
  bool ignored_tangents = false;    // file tangents dropped because normals were generated
};

// Places `local` with `world` (a node's world matrix) into `out`'s arrays and indices.
// Triangles touching a vertex whose position is not finite (in the file or after the
// transform) are dropped; such vertices are then set to the origin so that every stored float
// is finite. Normals: transformed by the inverse transpose, generated per `missing` when the
// file has none, and repaired (from the generated ones) where zero or not finite. Tangents:
// from the file when it has both normals and tangents, else generated from the UV set
// local.tangent_texcoord when present, else left empty.
void build_primitive(const LocalPrimitive& local, const glm::dmat4& world, MissingNormals missing, Primitive& out,
                     BuildReport& report);

// Gives a primitive that has NORMAL and a UV set but no TANGENT the tangents a glTF TANGENT
// attribute would hold: generate_tangents in the primitive's local space, against its unit
// local normals (the area-weighted face normal where a file normal is zero or not finite).
// Generated in local space rather than per node instance, they are one attribute of the mesh
// that the cooked glTF can carry: every instance, the bake and a runtime reading TANGENT then
// build the same frames (docs/import.md, "Tangents"). Leaves other primitives unchanged.
void generate_local_tangents(LocalPrimitive& local);

// Generated tangents for a triangle list (exposed for tests): per triangle the UV derivative
// dP/du (and dP/dv for the handedness), accumulated per vertex weighted by triangle area,
// Gram-Schmidt against the vertex normal; w = +1 when cross(n, t) points along +dP/dv, else
// -1 (MikkTSpace's convention on glTF UVs as stored). Vertices whose triangles all have
// degenerate UVs get frame_from_normal's tangent and w = +1.
std::vector<glm::vec4> generate_tangents(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                                         const std::vector<glm::vec2>& uvs, const std::vector<std::uint32_t>& triangles);

} // namespace slf::cook::import
