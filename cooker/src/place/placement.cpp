// SPDX-License-Identifier: Apache-2.0
// Sample placement (placement.h): option validation, the choice of mode and UV set per
// object, and vertex mode; texel mode is texel_raster.cpp, overlap detection uv_overlap.cpp.
// Based on: Miandji, Kronander & Unger 2013, Sec. 3 (HRDFs on a regular (u, v) grid, or per
// vertex where no unique parameterization exists).
#include "slf/cook/place/placement.h"

#include <cstdint>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "texel_raster.h"
#include "uv_overlap.h"

namespace slf::cook {

namespace {

using place::UvTriangle;

const std::vector<glm::vec2>& uv_array(const Primitive& p, int set) {
  return set == 0 ? p.texcoord0 : p.texcoord1;
}

std::string set_name(int set) { return set == 0 ? "TEXCOORD_0" : "TEXCOORD_1"; }

bool has_triangles(const Mesh& m) {
  for (const Primitive& p : m.primitives) {
    if (p.triangle_count() > 0) return true;
  }
  return false;
}

// Whether any primitive with triangles has the set, and whether all of them do.
std::pair<bool, bool> set_presence(const Mesh& m, int set) {
  bool any = false, all = true;
  for (const Primitive& p : m.primitives) {
    if (p.triangle_count() == 0) continue;
    if (uv_array(p, set).empty()) {
      all = false;
    } else {
      any = true;
    }
  }
  return {any, all};
}

std::vector<UvTriangle> uv_triangles(const Mesh& m, int set) {
  std::vector<UvTriangle> out;
  for (std::size_t pi = 0; pi < m.primitives.size(); ++pi) {
    const Primitive& p = m.primitives[pi];
    const auto& uv = uv_array(p, set);
    for (std::size_t t = 0; t < p.triangle_count(); ++t) {
      UvTriangle tri;
      tri.primitive = static_cast<int>(pi);
      tri.triangle = static_cast<std::uint32_t>(t);
      for (std::size_t c = 0; c < 3; ++c) tri.uv[c] = glm::dvec2(uv[p.indices[3 * t + c]]);
      out.push_back(tri);
    }
  }
  return out;
}

struct UvChoice {
  std::optional<int> set;            // the usable set, if any
  std::vector<std::string> rejected; // why each present set is unusable, TEXCOORD_1 first
  std::vector<UvTriangle> triangles; // of the usable set
};

// Checks TEXCOORD_1 then TEXCOORD_0 and keeps the first usable one.
UvChoice choose_uv_set(const Mesh& m) {
  UvChoice choice;
  if (!has_triangles(m)) {
    choice.rejected.push_back("no triangles");
    return choice;
  }
  bool any_present = false;
  for (int set : {1, 0}) {
    const auto [any, all] = set_presence(m, set);
    if (!any) continue;
    any_present = true;
    if (!all) {
      choice.rejected.push_back(set_name(set) + " missing on some primitives");
      continue;
    }
    std::vector<UvTriangle> tris = uv_triangles(m, set);
    bool in_range = true;
    for (const UvTriangle& t : tris) {
      for (const glm::dvec2& c : t.uv) {
        // 1 itself is the grid's far edge; beyond it a UV would wrap onto other texels.
        if (!(c.x >= 0.0 && c.x <= 1.0 && c.y >= 0.0 && c.y <= 1.0)) in_range = false;
      }
    }
    if (!in_range) {
      choice.rejected.push_back(set_name(set) + " outside [0, 1] (wraps)");
      continue;
    }
    const std::size_t overlaps = place::count_uv_overlaps(tris);
    if (overlaps > 0) {
      choice.rejected.push_back(set_name(set) + " overlaps in " +
                                (overlaps >= place::kMaxCountedOverlaps ? "at least " : "") +
                                std::to_string(overlaps) +
                                (overlaps == 1 ? " triangle pair" : " triangle pairs"));
      continue;
    }
    choice.set = set;
    choice.triangles = std::move(tris);
    return choice;
  }
  if (!any_present) choice.rejected.push_back("no UVs");
  return choice;
}

std::string join(const std::vector<std::string>& parts) {
  std::string s;
  for (const std::string& p : parts) s += (s.empty() ? "" : "; ") + p;
  return s;
}

std::string range_text() {
  return "[" + std::to_string(kMinPlacementResolution) + ", " +
         std::to_string(kMaxPlacementResolution) + "]";
}

bool valid_resolution(int r) {
  return r >= kMinPlacementResolution && r <= kMaxPlacementResolution;
}

// Resolutions per mesh, after checking every option (nothing is placed before this passes).
std::vector<int> resolve_resolutions(const Scene& scene, const PlacementOptions& options) {
  if (options.dilation_rings < 0 || options.dilation_rings > kMaxDilationRings) {
    throw std::invalid_argument("placement: dilation rings " +
                                std::to_string(options.dilation_rings) + " outside [0, " +
                                std::to_string(kMaxDilationRings) + "]");
  }
  for (const auto& [name, res] : options.resolution_overrides) {
    bool found = false;
    for (const Mesh& m : scene.meshes) found = found || m.name == name;
    if (!found) {
      throw std::invalid_argument("placement: resolution override names mesh '" + name +
                                  "', which the scene does not have");
    }
    if (!valid_resolution(res)) {
      throw std::invalid_argument("placement: mesh '" + name + "': resolution override " +
                                  std::to_string(res) + " outside " + range_text());
    }
  }
  std::vector<int> out;
  for (const Mesh& m : scene.meshes) {
    const auto it = options.resolution_overrides.find(m.name);
    out.push_back(it != options.resolution_overrides.end() ? it->second : options.resolution);
    if (!valid_resolution(out.back())) {
      throw std::invalid_argument("placement: mesh '" + m.name + "': default resolution " +
                                  std::to_string(out.back()) + " outside " + range_text());
    }
  }
  if (!valid_resolution(options.resolution)) {
    throw std::invalid_argument("placement: default resolution " +
                                std::to_string(options.resolution) + " outside " +
                                range_text());
  }
  return out;
}

void place_vertices(const Mesh& m, ObjectSamples& out) {
  out.kind = PlacementKind::vertex;
  out.width = out.height = 0;
  out.uv_set = 0;
  for (std::size_t pi = 0; pi < m.primitives.size(); ++pi) {
    const Primitive& p = m.primitives[pi];
    // The first triangle, and its corner, that uses each vertex.
    std::vector<std::int64_t> first(p.positions.size(), -1);
    for (std::size_t k = 0; k < p.indices.size(); ++k) {
      if (first[p.indices[k]] < 0) first[p.indices[k]] = static_cast<std::int64_t>(k);
    }
    for (std::size_t v = 0; v < p.positions.size(); ++v) {
      if (first[v] < 0) {
        out.lookup.push_back(-1);
        continue;
      }
      const auto k = static_cast<std::size_t>(first[v]);
      const std::size_t corner = k % 3;
      const glm::vec2 bary = corner == 0 ? glm::vec2(0, 0)
                             : corner == 1 ? glm::vec2(1, 0)
                                           : glm::vec2(0, 1);
      out.lookup.push_back(static_cast<std::int32_t>(out.points.size()));
      out.points.push_back({static_cast<int>(pi), static_cast<std::uint32_t>(k / 3), bary});
    }
  }
}

} // namespace

std::vector<ObjectSamples> place_samples(const Scene& scene, const PlacementOptions& options,
                                         PlacementReport* report) {
  const std::vector<int> resolutions = resolve_resolutions(scene, options);
  std::vector<ObjectSamples> objects;
  PlacementReport rep;
  for (std::size_t mi = 0; mi < scene.meshes.size(); ++mi) {
    const Mesh& m = scene.meshes[mi];
    ObjectSamples obj;
    obj.name = m.name;
    obj.mesh = static_cast<int>(mi);
    ObjectPlacementReport r;
    r.name = m.name;
    r.mesh = obj.mesh;

    UvChoice choice;
    if (options.mode != PlacementMode::vertex) choice = choose_uv_set(m);
    if (options.mode == PlacementMode::texel && !choice.set) {
      throw std::invalid_argument("placement: mesh '" + m.name +
                                  "': texel mode asked for but no usable UV set (" +
                                  join(choice.rejected) + ")");
    }
    if (choice.set) {
      const int res = resolutions[mi];
      place::TexelPlacement tp = place::place_texels(choice.triangles, res, options.dilation_rings);
      obj.kind = PlacementKind::texel_grid;
      obj.width = obj.height = res;
      obj.uv_set = *choice.set;
      obj.points = std::move(tp.points);
      obj.lookup = std::move(tp.lookup);
      r.covered_texels = tp.covered;
      r.dilated_texels = tp.dilated;
      r.reason = *choice.set == 1 ? "TEXCOORD_1"
                 : choice.rejected.empty()
                     ? "TEXCOORD_0 (no overlaps)"
                     : "TEXCOORD_0 (no overlaps; " + join(choice.rejected) + ")";
    } else {
      place_vertices(m, obj);
      r.reason = options.mode == PlacementMode::vertex ? "vertex: forced"
                                                        : "vertex: " + join(choice.rejected);
    }
    r.kind = obj.kind;
    r.width = obj.width;
    r.height = obj.height;
    r.samples = obj.points.size();
    objects.push_back(std::move(obj));
    rep.objects.push_back(std::move(r));
  }
  if (report) *report = std::move(rep);
  return objects;
}

std::string format_placement_report(const PlacementReport& report) {
  std::ostringstream s;
  for (const ObjectPlacementReport& r : report.objects) {
    s << "mesh '" << r.name << "': ";
    if (r.kind == PlacementKind::texel_grid) {
      s << "texel " << r.width << "x" << r.height << ", " << r.reason << ": " << r.covered_texels
        << " covered + " << r.dilated_texels << " dilated texels, ";
    } else {
      s << r.reason << ": ";
    }
    s << r.samples << " samples\n";
  }
  return s.str();
}

} // namespace slf::cook
