// SPDX-License-Identifier: Apache-2.0
// Sample placement (DESIGN.md: import -> place -> bake): decides, per object (Scene mesh),
// where its HRDFs are measured, either as a texel grid in a lightmap UV set or as one HRDF
// per vertex (Miandji, Kronander & Unger 2013, Sec. 3: "a regular (u, v) grid ... or per
// vertex"). The output is the contract with the bake in sample_points.h.
//
// Texel mode (docs/bake.md, "Sample placement"):
// - UV set: TEXCOORD_1 when every primitive of the object has it and it is usable, else
//   TEXCOORD_0 when usable. Usable means: the object has triangles, every UV lies in
//   [0, 1] (the grid's far edge 1 is allowed, anything beyond would wrap), and no two
//   triangles of the object overlap in UV space by more than a small area tolerance (shared
//   edges and shared corners are not overlaps).
// - Coverage is conservative: a texel is covered when its square, shrunk by 1e-7 texels,
//   meets a triangle's UV footprint (centre or not); a triangle that meets none that way (a
//   zero-area one on a texel boundary) covers the texels its closed footprint touches. So
//   every triangle, even a sliver thinner than a texel, covers at least one texel.
// - A covered texel's sample is the point of one covering triangle nearest the texel centre
//   in UV space (clamped barycentrics). The triangle is the first, in (primitive, triangle)
//   order, whose UV triangle contains the centre; else the one whose intersection with the
//   texel square has the largest area; else (zero areas only) the first covering one.
// - Dilation: `dilation_rings` times, every texel without a sample that has an 8-neighbour
//   with one takes the neighbour's sample (the same index into `points`, no new point), the
//   neighbour whose sample lies nearest the texel centre in UV space, first in scan order on
//   ties. One ring already gives every texel a bilinear lookup inside a triangle can touch.
// - `points` are in row-major order of the covered texels they belong to.
// Vertex mode: for each primitive, for each vertex used by some triangle, one point: the
// vertex as a barycentric corner of the first triangle that uses it. `lookup` has one entry
// per vertex of each primitive (primitives in order); a vertex no triangle uses gets -1.
//
// Thread safety: pure functions of their arguments. Safe on any Scene that keeps scene.h's
// invariants (indices in range, finite values); UVs are not trusted beyond that.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "slf/cook/place/sample_points.h"
#include "slf/cook/import/scene.h"

namespace slf::cook {

inline constexpr int kMinPlacementResolution = 1;
inline constexpr int kMaxPlacementResolution = 8192;
inline constexpr int kMaxDilationRings = 16;

enum class PlacementMode {
  automatic, // texel mode where a usable UV set exists, else vertex mode
  texel,     // texel mode; an object with no usable UV set is an error
  vertex,    // vertex mode for every object
};

struct PlacementOptions {
  int resolution = 64; // texels per side of each object's grid, in [1, 8192]
  // Per-object resolution by Scene mesh name (applies to every mesh of that name). Every
  // name must exist in the scene and every value must be in [1, 8192].
  std::map<std::string, int> resolution_overrides;
  PlacementMode mode = PlacementMode::automatic;
  int dilation_rings = 2; // in [0, 16]
};

struct ObjectPlacementReport {
  std::string name; // Scene::meshes[mesh].name
  int mesh = -1;
  PlacementKind kind = PlacementKind::texel_grid;
  // Why this mode and UV set: "TEXCOORD_1", "TEXCOORD_0 (no overlaps)", or for vertex mode
  // "vertex: " and the reasons each present UV set was rejected, "; "-separated, TEXCOORD_1
  // first: "TEXCOORD_0 overlaps in 3 triangle pairs" ("1 triangle pair"; "at least 10000
  // triangle pairs" where counting stopped), "TEXCOORD_0 outside [0, 1] (wraps)",
  // "TEXCOORD_1 missing on some primitives"; or "vertex: no UVs", "vertex: no triangles",
  // "vertex: forced". Texel mode in TEXCOORD_0 after a rejected TEXCOORD_1 says so:
  // "TEXCOORD_0 (no overlaps; TEXCOORD_1 overlaps in 2 triangle pairs)".
  std::string reason;
  int width = 0; // texel mode: the grid; vertex mode: 0
  int height = 0;
  std::size_t covered_texels = 0; // texels with a sample of their own
  std::size_t dilated_texels = 0; // texels that took a neighbour's sample
  std::size_t samples = 0;        // ObjectSamples::points.size()
};

struct PlacementReport {
  std::vector<ObjectPlacementReport> objects; // in Scene::meshes order
};

// One ObjectSamples per Scene mesh, in order, as the header comment describes; when `report`
// is not null it is overwritten with one entry per mesh. Deterministic: the same inputs give
// identical outputs. Throws std::invalid_argument, before placing anything, for a default
// resolution, override value or dilation ring count out of range (naming the object and the
// value) or an override naming no mesh; and, in PlacementMode::texel, for an object with no
// usable UV set (naming the object and why).
std::vector<ObjectSamples> place_samples(const Scene& scene, const PlacementOptions& options,
                                         PlacementReport* report = nullptr);

// A human-readable table of the report, one line per object, for the CLI and logs.
std::string format_placement_report(const PlacementReport& report);

} // namespace slf::cook
