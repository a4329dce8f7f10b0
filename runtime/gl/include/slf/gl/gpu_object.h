// SPDX-License-Identifier: Apache-2.0
// One cooked object's surface light field on the GPU, laid out as the shaders decode it
// (shaders/slf_layout.h, docs/runtime.md): per plane its HRDF info, its coefficients as rank
// layers (layer j holds the j-th coefficient of every HRDF, so LOD l reads exactly the first
// ceil(t / 2^l) layers) and its dictionary textures; per object the sample lookup and a uniform
// block. Layers can arrive later than the rest (streaming.h): an object draws with the layers
// that are resident.
//
// Threading: prepare_object() is pure CPU work for any thread; everything else needs the GL
// context current on the calling thread. Safe on any SlfObject that loaded (the reader
// validated it); limits of the GPU layout or of the context are errors, never a crash.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "slf/format/slf_asset.h"
#include "slf/gl/gl_result.h"
#include "slf/gl/upload_ring.h"

namespace slf::gl {

// An object's GPU data in host memory, ready to upload: what the streaming thread builds.
struct PreparedPlane {
  Method method = Method::ceob;
  int m1 = 0, m2 = 0, subsample = 1;
  std::uint32_t atoms = 0, clusters = 0, layers = 0; // layers: the largest coefficient count
  std::uint64_t n = 0;
  std::vector<std::uint32_t> info;               // 2 words per HRDF
  std::vector<std::vector<std::uint32_t>> ranks; // layers x n packed coefficients
  // Dictionary textures as fp16 bits: width x height x depth each (empty when unused).
  std::vector<std::uint16_t> dict_a, dict_b;
  int a_width = 0, a_height = 0, a_layers = 0, b_width = 0, b_height = 0, b_layers = 0;
};

struct PreparedObject {
  std::string name;
  PlacementKind placement = PlacementKind::texel_grid;
  int width = 0, height = 0;            // texel grid
  int uv_set = 0;                       // texel grid: the TEXCOORD_n of its lightmap UVs
  std::vector<std::int32_t> lookup;     // width x height (texel grid) or vertex_count (vertex) HRDFs, -1 none
  std::array<PreparedPlane, 3> planes;
  std::uint64_t asset_bytes = 0;        // the planes' stored bytes in the asset (Codec::byte_cost)
};

// Converts a loaded object to the GPU layout. Fails, naming the object and plane, where the
// layout cannot hold it: m1 or m2 above 256 (CEOB indices are (row << 8) | column), more than
// 65535 clusters or 65536 atoms, a texel grid without a sample lookup.
GlResult<PreparedObject> prepare_object(const SlfObject& object);

struct GpuMemory {
  std::uint64_t resident = 0;     // bytes on the GPU now
  std::uint64_t total = 0;        // bytes once every layer is resident
  std::uint64_t coefficients = 0; // of total, the coefficient rank layers (what streams)
};

class GpuObject {
public:
  // Creates every resource and uploads everything but the coefficient layers (`upload_layers`
  // adds them, coarse first); with all_layers, those too. Fails naming the object when a
  // resource exceeds the context's limits (texture layers, storage block size).
  static GlResult<GpuObject> create(const PreparedObject& object, bool all_layers);
  GpuObject(GpuObject&&) noexcept;
  GpuObject& operator=(GpuObject&&) noexcept;
  GpuObject(const GpuObject&) = delete;
  GpuObject& operator=(const GpuObject&) = delete;
  ~GpuObject();

  // Uploads rank layer `layer` of plane `plane` (layers must arrive in order per plane),
  // through `ring` when it has room this frame, else directly; returns the bytes uploaded.
  std::uint64_t upload_layer(const PreparedObject& object, int plane, std::uint32_t layer, UploadRing* ring = nullptr);
  std::uint32_t resident_layers(int plane) const { return planes_[plane].resident; }
  std::uint32_t layers(int plane) const { return planes_[plane].layers; }
  bool fully_resident() const;
  Method method() const { return planes_[0].method; }
  PlacementKind placement() const { return placement_; }
  int uv_set() const { return uv_set_; }
  // Its samples across, for LOD selection: a texel grid's larger side, the square root of a
  // vertex count.
  double texels_across() const;
  // Vertex placement: the HRDF of each vertex of the object, primitive by primitive (the sample
  // lookup, kept on the CPU for the vertex attributes); empty for a texel grid.
  const std::vector<std::int32_t>& vertex_lookup() const { return vertex_lookup_; }

  // Binds the object's buffers, textures and uniform block for a draw or dispatch at LOD level
  // `lod_level`: each plane decodes at most ceil(T / 2^l) coefficients per HRDF (T its largest
  // count, slf/core/lod.h) and only the layers that are resident.
  void bind(int lod_level) const;
  // The LOD levels of the object (the most of any plane, slf/core/lod.h).
  int lod_levels() const;
  // The finest level at or above `lod_level` that the resident layers can draw in full: what
  // bind() effectively decodes while layers are still streaming in.
  int resident_lod(int lod_level) const;
  GpuMemory memory() const;
  std::uint64_t asset_bytes() const { return asset_bytes_; }

private:
  struct Plane {
    Method method = Method::ceob;
    int m1 = 0, m2 = 0, subsample = 1;
    std::uint32_t atoms = 0, clusters = 0, layers = 0, resident = 0;
    std::uint64_t n = 0;
    GLuint info = 0, coefficients = 0, dict_a = 0, dict_b = 0;
    std::uint64_t base_bytes = 0, layer_bytes = 0; // info + dictionaries; one layer
  };
  GpuObject() = default;
  void release();
  std::array<Plane, 3> planes_{};
  PlacementKind placement_ = PlacementKind::texel_grid;
  int width_ = 0, height_ = 0, uv_set_ = 0;
  std::vector<std::int32_t> vertex_lookup_;
  GLuint lookup_ = 0, ubo_ = 0;
  std::uint64_t asset_bytes_ = 0, lookup_bytes_ = 0;
};

} // namespace slf::gl
