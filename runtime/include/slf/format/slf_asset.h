// SPDX-License-Identifier: Apache-2.0
// SlfAsset: the in-memory contents of one .slf file, objects -> three planes (Y, Cb, Cr), each
// an EncodedPlane with the parameters it was cooked with and the metrics measured at cook
// time. The writer (slf/cook/slf_writer.h) serialises it and the reader (slf_reader.h)
// rebuilds it; write then read gives back field-for-field equal values (docs/format.md).
//
// Plain value types: the asset owns all its data, and may be read from any number of threads.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "slf/core/encoded_plane.h"

namespace slf {

// Where the object's HRDFs live on its surface. The bake (issue 3) fills it. The grid size,
// vertex count and UV set are stored as given (a texel grid usually has fewer HRDFs than
// width * height: uncovered texels hold none); `lookup` maps each texel or vertex to its HRDF,
// and when present the format checks it against the placement and the planes (docs/format.md,
// "Sample lookup").
enum class PlacementKind : std::uint8_t { texel_grid = 0, vertex = 1 };
inline constexpr int kPlacementKindCount = 2;

struct Placement {
  PlacementKind kind = PlacementKind::texel_grid;
  std::uint32_t width = 0;        // texel grid size in the lightmap UV space
  std::uint32_t height = 0;
  std::uint64_t vertex_count = 0; // vertex placement: one HRDF per vertex
  std::uint32_t uv_set = 0;       // glTF TEXCOORD_<uv_set> of the lightmap UVs
  // Texel -> HRDF (cook::ObjectSamples::lookup): texel grid, width * height entries row-major
  // (row 0 at v = 0); vertex, vertex_count entries (each primitive's vertices in order). Each
  // is an HRDF index (< every plane's n) or -1 where no HRDF is (uncovered texels, unused
  // vertices). Empty: the file has none (1.0 files, or assets made without one).
  std::vector<std::int32_t> lookup;
  friend bool operator==(const Placement&, const Placement&) = default;
};

// What the bake was run with, as far as a reader needs it (slf::cook::BakeParams holds the
// full settings): the angular resolution, samples per pixel, the seed, and Eq. 5's peak l
// (the brightest light's emitted radiance) the metrics were measured against.
struct BakeInfo {
  std::uint32_t m1 = 0;
  std::uint32_t m2 = 0;
  std::uint32_t spp = 0;
  std::uint64_t seed = 0;
  double peak = 1.0;
  friend bool operator==(const BakeInfo&, const BakeInfo&) = default;
};

// The codec parameters a plane was cooked with, with the paper's names (docs/codecs.md).
// Method, angular resolution, subsampling and k as stored live in the EncodedPlane; these
// are the requested values (tau is the requested cluster count: SH ignores it).
struct PlaneCodecParams {
  std::uint32_t tau = 0;
  std::uint32_t k = 0;
  std::uint32_t t = 0;
  double epsilon = 0.0;
  friend bool operator==(const PlaneCodecParams&, const PlaneCodecParams&) = default;
};

// Quality measured at cook time (docs/metrics.md); PSNRs are +inf for exact reconstructions.
// Never NaN (the writer rejects it, the reader too).
struct CookMetrics {
  double psnr_eq5 = 0.0;
  double psnr = 0.0;
  double rmse = 0.0;
  std::uint64_t bytes = 0; // Codec::byte_cost: the storage cost the codec accounts for
  friend bool operator==(const CookMetrics&, const CookMetrics&) = default;
};

struct SlfPlane {
  EncodedPlane encoded;
  PlaneCodecParams params;
  CookMetrics metrics;
};

struct SlfObject {
  std::string name; // UTF-8, as given (the glTF node or mesh name)
  Placement placement;
  BakeInfo bake;
  std::array<SlfPlane, 3> planes; // indexed by PlaneId (raw_slf.h): Y, Cb, Cr
  CookMetrics rgb;                // the object as linear RGB; bytes = sum of the planes (not stored: the reader derives it)
};

struct SlfAsset {
  std::vector<SlfObject> objects;
};

} // namespace slf
