// SPDX-License-Identifier: Apache-2.0
// Topology, transforms, normals and tangents for imported primitives (mesh_build.h).
//
// based on: the glTF 2.0 specification, 3.7.2.1 (primitive topologies), 3.7.2.1 "meshes"
// (normals: "When normals are not specified, client implementations MUST calculate flat
// normals and the provided tangents (if present) MUST be ignored"; tangent w is the
// handedness: bitangent = cross(normal, tangent.xyz) * w); Lengyel 2001, "Computing Tangent
// Space Basis Vectors for an Arbitrary Mesh" (per-triangle UV derivatives); Mikkelsen 2008,
// "Simulation of Wrinkled Surfaces Revisited" (MikkTSpace: Gram-Schmidt against the vertex
// normal, handedness from the UV orientation).
#include "mesh_build.h"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "slf/math/tangent_frame.h"

namespace slf::cook::import {
namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(glm::vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }
bool finite(glm::vec4 v) { return finite(glm::vec3(v)) && std::isfinite(v.w); }

// Unit normal or nullopt-like zero when `v` is zero or not finite.
glm::vec3 unit_or_zero(glm::dvec3 v) {
  const double len = glm::length(v);
  if (!(len > 1e-300) || !std::isfinite(len)) return glm::vec3(0.0f);
  const glm::vec3 u = glm::vec3(v / len);
  return finite(u) ? u : glm::vec3(0.0f);
}

// Area-weighted vertex normals: the sum of cross(e1, e2) (twice the area times the face
// normal) over the triangles sharing each vertex index.
std::vector<glm::vec3> area_weighted_normals(const std::vector<glm::vec3>& p, const std::vector<std::uint32_t>& tri) {
  std::vector<glm::dvec3> acc(p.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
    const glm::dvec3 a(p[tri[t]]), b(p[tri[t + 1]]), c(p[tri[t + 2]]);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    for (int k = 0; k < 3; ++k) acc[tri[t + static_cast<std::size_t>(k)]] += n;
  }
  std::vector<glm::vec3> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = unit_or_zero(acc[i]);
  return out;
}

template <class T> void gather(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  if (v.empty()) return;
  std::vector<T> out(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) out[i] = v[order[i]];
  v = std::move(out);
}

} // namespace

std::vector<std::uint32_t> triangulate(int mode, const std::vector<std::uint32_t>& idx, std::size_t& leftover) {
  std::vector<std::uint32_t> out;
  leftover = 0;
  const std::size_t n = idx.size();
  if (mode == 4) {
    leftover = n % 3;
    out.assign(idx.begin(), idx.end() - static_cast<std::ptrdiff_t>(leftover));
    return out;
  }
  if (n < 3) {
    leftover = n;
    return out;
  }
  out.reserve((n - 2) * 3);
  for (std::size_t i = 0; i + 2 < n; ++i) {
    if (mode == 5) {
      out.push_back(idx[i]);
      out.push_back(idx[i + 1 + i % 2]);
      out.push_back(idx[i + 2 - i % 2]);
    } else {
      out.push_back(idx[i + 1]);
      out.push_back(idx[i + 2]);
      out.push_back(idx[0]);
    }
  }
  return out;
}

std::vector<glm::vec4> generate_tangents(const std::vector<glm::vec3>& p, const std::vector<glm::vec3>& n,
                                         const std::vector<glm::vec2>& uv, const std::vector<std::uint32_t>& tri) {
  std::vector<glm::dvec3> t_acc(p.size(), glm::dvec3(0.0)), b_acc(p.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
    const std::uint32_t i0 = tri[t], i1 = tri[t + 1], i2 = tri[t + 2];
    const glm::dvec3 e1 = glm::dvec3(p[i1]) - glm::dvec3(p[i0]);
    const glm::dvec3 e2 = glm::dvec3(p[i2]) - glm::dvec3(p[i0]);
    const glm::dvec2 d1 = glm::dvec2(uv[i1]) - glm::dvec2(uv[i0]);
    const glm::dvec2 d2 = glm::dvec2(uv[i2]) - glm::dvec2(uv[i0]);
    const double r = d1.x * d2.y - d2.x * d1.y;
    if (!(std::abs(r) > 1e-20) || !std::isfinite(r)) continue; // degenerate UVs: no direction
    const glm::dvec3 dpdu = (e1 * d2.y - e2 * d1.y) / r;
    const glm::dvec3 dpdv = (e2 * d1.x - e1 * d2.x) / r;
    const double area = 0.5 * glm::length(glm::cross(e1, e2));
    const double lu = glm::length(dpdu), lv = glm::length(dpdv);
    if (!(lu > 0.0) || !(lv > 0.0) || !std::isfinite(lu) || !std::isfinite(lv) || !(area > 0.0)) continue;
    for (std::uint32_t i : {i0, i1, i2}) {
      t_acc[i] += dpdu / lu * area;
      b_acc[i] += dpdv / lv * area;
    }
  }
  std::vector<glm::vec4> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const glm::dvec3 nn(n[i]);
    const glm::dvec3 t = t_acc[i] - nn * glm::dot(nn, t_acc[i]);
    const double len = glm::length(t);
    if (!(len > 1e-12 * std::max(glm::length(t_acc[i]), 1e-300)) || !std::isfinite(len)) {
      out[i] = glm::vec4(slf::frame_from_normal(n[i]).t, 1.0f);
      continue;
    }
    const glm::dvec3 tu = t / len;
    // MikkTSpace run on the glTF UVs as they are, as the glTF spec asks for generated
    // tangents: the bitangent cross(n, t) * w follows +dP/dv. The exporters' TANGENT data in
    // the Cube, Suzanne and MultiUVTest samples agree (tests/cooker/import).
    const double s = glm::dot(glm::cross(nn, tu), b_acc[i]);
    out[i] = glm::vec4(glm::vec3(tu), s < 0.0 ? -1.0f : 1.0f);
  }
  return out;
}

void generate_local_tangents(LocalPrimitive& local) {
  const std::vector<glm::vec2>& uv = local.tangent_texcoord == 1 ? local.texcoord1 : local.texcoord0;
  if (local.normals.empty() || !local.tangents.empty() || uv.empty()) return;
  const std::vector<glm::vec3> faces = area_weighted_normals(local.positions, local.triangles);
  std::vector<glm::vec3> normals(local.normals.size());
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const glm::vec3 n = unit_or_zero(glm::dvec3(local.normals[i]));
    normals[i] = n != glm::vec3(0.0f) ? n : faces[i] != glm::vec3(0.0f) ? faces[i] : glm::vec3(0, 0, 1);
  }
  local.tangents = generate_tangents(local.positions, normals, uv, local.triangles);
  local.generated_tangents = true;
}

void build_primitive(const LocalPrimitive& local, const glm::dmat4& world, MissingNormals missing, Primitive& out,
                     BuildReport& report) {
  const std::size_t nv = local.positions.size();
  const glm::dmat3 m3(world);
  const double det = glm::determinant(m3);
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(m3));
  const bool mirrored = det < 0.0;

  // Positions, with the non-finite ones marked.
  out.positions.resize(nv);
  std::vector<char> bad(nv, 0);
  for (std::size_t i = 0; i < nv; ++i) {
    const glm::dvec4 w = world * glm::dvec4(glm::dvec3(local.positions[i]), 1.0);
    out.positions[i] = glm::vec3(w);
    if (!finite(local.positions[i]) || !finite(out.positions[i])) {
      bad[i] = 1;
      ++report.nonfinite_vertices;
      out.positions[i] = glm::vec3(0.0f);
    }
  }

  // Triangles: drop those touching a bad vertex; undo a mirror by swapping two corners.
  out.indices.clear();
  out.indices.reserve(local.triangles.size());
  for (std::size_t t = 0; t + 2 < local.triangles.size(); t += 3) {
    const std::uint32_t a = local.triangles[t], b = local.triangles[t + 1], c = local.triangles[t + 2];
    if (bad[a] || bad[b] || bad[c]) {
      ++report.dropped_triangles;
      continue;
    }
    out.indices.push_back(a);
    out.indices.push_back(mirrored ? c : b);
    out.indices.push_back(mirrored ? b : c);
  }

  out.texcoord0 = local.texcoord0;
  out.texcoord1 = local.texcoord1;
  out.colors = local.colors;
  for (auto* uvs : {&out.texcoord0, &out.texcoord1})
    for (glm::vec2& uv : *uvs)
      if (!finite(uv)) {
        uv = glm::vec2(0.0f);
        ++report.repaired;
      }
  for (glm::vec4& c : out.colors)
    if (!finite(c)) {
      c = glm::vec4(1.0f);
      ++report.repaired;
    }

  // Normals.
  const bool file_normals = !local.normals.empty();
  if (!file_normals && missing == MissingNormals::flat) {
    // Every triangle gets its own corners, so each vertex has exactly one face.
    const std::vector<std::uint32_t> order = out.indices;
    gather(out.positions, order);
    gather(out.texcoord0, order);
    gather(out.texcoord1, order);
    gather(out.colors, order);
    for (std::size_t i = 0; i < out.indices.size(); ++i) out.indices[i] = static_cast<std::uint32_t>(i);
  }
  const std::vector<glm::vec3> generated = area_weighted_normals(out.positions, out.indices);
  out.normals.resize(out.positions.size());
  for (std::size_t i = 0; i < out.positions.size(); ++i) {
    glm::vec3 nrm = file_normals ? unit_or_zero(normal_matrix * glm::dvec3(local.normals[i])) : generated[i];
    if (nrm == glm::vec3(0.0f)) {
      if (file_normals) ++report.repaired;
      nrm = generated[i];
    }
    // A vertex in no (finite, non-degenerate) triangle has no normal at all; any unit vector
    // keeps the array valid, and nothing ever shades it.
    out.normals[i] = nrm == glm::vec3(0.0f) ? glm::vec3(0, 0, 1) : nrm;
  }
  report.generated_normals = !file_normals;

  // Tangents.
  out.tangents.clear();
  const std::vector<glm::vec2>& tuv = local.tangent_texcoord == 1 ? out.texcoord1 : out.texcoord0;
  out.generated_tangents.clear();
  if (file_normals && !local.tangents.empty()) {
    // The file's tangents, or those generate_local_tangents gave a primitive without them:
    // either way a local attribute placed by the node transform (tangents transform like
    // positions, and M t stays orthogonal to the normal matrix's M^-T n).
    report.generated_tangents = local.generated_tangents;
    if (local.generated_tangents) out.generated_tangents = local.tangents;
    out.tangents.resize(nv);
    bool any_bad = false;
    for (std::size_t i = 0; i < nv; ++i) {
      const glm::vec4 t = local.tangents[i];
      const glm::dvec3 tw = m3 * glm::dvec3(glm::vec3(t));
      const glm::dvec3 nn(out.normals[i]);
      const glm::vec3 ortho = unit_or_zero(tw - nn * glm::dot(nn, tw));
      if (!finite(t) || ortho == glm::vec3(0.0f)) {
        any_bad = true;
        continue;
      }
      const float w = (t.w < 0.0f ? -1.0f : 1.0f) * (mirrored ? -1.0f : 1.0f);
      out.tangents[i] = glm::vec4(ortho, w);
    }
    if (any_bad) {
      ++report.repaired;
      out.generated_tangents.clear(); // the frames are no longer the local attribute's
      if (!tuv.empty()) {
        out.tangents = generate_tangents(out.positions, out.normals, tuv, out.indices);
        report.generated_tangents = true;
      } else {
        for (std::size_t i = 0; i < nv; ++i)
          if (out.tangents[i] == glm::vec4(0.0f)) out.tangents[i] = glm::vec4(slf::frame_from_normal(out.normals[i]).t, 1.0f);
      }
    }
  } else if (!tuv.empty()) {
    report.ignored_tangents = !local.tangents.empty();
    out.tangents = generate_tangents(out.positions, out.normals, tuv, out.indices);
    report.generated_tangents = true;
  }
}

} // namespace slf::cook::import
