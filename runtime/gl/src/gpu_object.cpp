// SPDX-License-Identifier: Apache-2.0
#include "slf/gl/gpu_object.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <glm/gtc/packing.hpp>

#include "slf/core/lod.h"
#include "slf_layout.h"

namespace slf::gl {
namespace {

constexpr const char* kPlaneNames[3] = {"Y", "Cb", "Cr"};

std::uint16_t half(float v) { return glm::packHalf1x16(v); }

// The dictionary of `plane` laid out as the method's textures (slf_layout.h).
void prepare_dictionary(const EncodedPlane& e, PreparedPlane& out) {
  const int m1 = e.m1, m2 = e.m2;
  const std::size_t m = e.hrdf_size(), clusters = e.clusters(), k = e.atoms;
  switch (e.method) {
  case Method::ceob: {
    // A: U of every cluster x exemplar (layer c k + a, texel (x = r, y = xi1)), then the mean of
    // every cluster (layer clusters k + c, texel (x = xi2, y = xi1)); width max(m1, m2), height
    // m1. B: V at m2 (layer c k + a, texel (x = c, y = xi2)). The shader samples U's columns at
    // texel centres, so U's padding columns (m2 > m1) are never read; a mean's padding columns
    // (m1 > m2) repeat its last column, so that filtering into them is the clamp to edge that
    // the unpadded textures get (ceob.glsl).
    const std::size_t width = static_cast<std::size_t>(std::max(m1, m2)), height = static_cast<std::size_t>(m1);
    out.a_width = static_cast<int>(width);
    out.a_height = m1;
    out.b_width = out.b_height = m2;
    out.a_layers = static_cast<int>(clusters * k + clusters);
    out.b_layers = static_cast<int>(clusters * k);
    out.dict_a.assign(width * height * (clusters * k + clusters), half(0.0f));
    out.dict_b.resize(static_cast<std::size_t>(m2) * m2 * clusters * k);
    const CeobLayout layout{m1, m2};
    for (std::size_t c = 0; c < clusters; ++c) {
      const float* mean = e.cluster_dictionary(c);
      for (std::size_t a = 0; a < k; ++a) {
        const float* base = mean + layout.pair_offset(a);
        const std::size_t layer = c * k + a;
        for (std::size_t row = 0; row < height; ++row)
          for (std::size_t r = 0; r < static_cast<std::size_t>(m1); ++r) // row-major U(xi1, r)
            out.dict_a[(layer * height + row) * width + r] = half(base[row * m1 + r]);
        for (std::size_t j = 0; j < static_cast<std::size_t>(m2) * m2; ++j)
          out.dict_b[layer * m2 * m2 + j] = half(base[layout.u_floats() + j]);
      }
      const std::size_t layer = clusters * k + c;
      for (std::size_t row = 0; row < height; ++row)
        for (std::size_t x = 0; x < width; ++x) // row-major mu(xi1, xi2)
          out.dict_a[(layer * height + row) * width + x] = half(mean[row * m2 + std::min<std::size_t>(x, m2 - 1)]);
    }
    break;
  }
  case Method::cpca:
  case Method::ksvd: {
    // Images of m2 x m1 (x = xi2, y = xi1): alpha = xi2 + xi1 m2 is already that row-major order.
    const bool cpca = e.method == Method::cpca;
    const std::size_t images = clusters * k;
    out.a_width = out.b_width = m2;
    out.a_height = out.b_height = m1;
    if (cpca) {
      out.a_layers = static_cast<int>(clusters);
      out.b_layers = static_cast<int>(images);
      out.dict_a.resize(m * clusters);
      out.dict_b.resize(m * images);
    } else {
      out.a_layers = static_cast<int>(images);
      out.dict_a.resize(m * images);
    }
    for (std::size_t c = 0; c < clusters; ++c) {
      const float* base = e.cluster_dictionary(c);
      if (cpca)
        for (std::size_t alpha = 0; alpha < m; ++alpha) out.dict_a[c * m + alpha] = half(base[alpha]);
      const float* matrix = cpca ? base + m : base; // m x k, row-major (alpha, component)
      std::vector<std::uint16_t>& images_out = cpca ? out.dict_b : out.dict_a;
      for (std::size_t alpha = 0; alpha < m; ++alpha)
        for (std::size_t j = 0; j < k; ++j) images_out[(c * k + j) * m + alpha] = half(matrix[alpha * k + j]);
    }
    break;
  }
  case Method::sh: break; // analytic basis
  }
}

GlResult<PreparedPlane> prepare_plane(const SlfPlane& sp, const std::string& where) {
  const EncodedPlane& e = sp.encoded;
  const auto fail = [&](const std::string& what) { return GlResult<PreparedPlane>::failure(where + ": " + what); };
  if (e.method == Method::ceob && (e.m1 > SLF_GPU_MAX_ANGULAR || e.m2 > SLF_GPU_MAX_ANGULAR))
    return fail(fmt::format("{}x{} directions: the GPU layout holds at most {} per axis", e.m1, e.m2, SLF_GPU_MAX_ANGULAR));
  if (e.clusters() > 65535) return fail(fmt::format("{} clusters: the GPU layout holds at most 65535", e.clusters()));
  if (e.atoms > 65536) return fail(fmt::format("{} atoms: the GPU layout holds at most 65536", e.atoms));
  PreparedPlane out;
  out.method = e.method;
  out.m1 = e.m1;
  out.m2 = e.m2;
  out.subsample = e.subsample;
  out.atoms = e.atoms;
  out.clusters = static_cast<std::uint32_t>(e.clusters());
  out.n = e.n();
  out.layers = lod_budget(e);
  out.info.resize(2 * e.n());
  for (std::size_t i = 0; i < e.n(); ++i) {
    const std::uint32_t exemplar = e.exemplar_of.empty() ? 0u : e.exemplar_of[i];
    out.info[2 * i] = e.cluster_of[i] | (exemplar << 16);
    out.info[2 * i + 1] = static_cast<std::uint32_t>(e.coefficient_count(i));
  }
  out.ranks.assign(out.layers, std::vector<std::uint32_t>(e.n(), 0u));
  for (std::size_t i = 0; i < e.n(); ++i)
    for (std::size_t j = 0; j < e.coefficient_count(i); ++j) {
      const Coefficient& c = e.coefficients[e.coefficient_offset[i] + j];
      const std::uint32_t index =
          e.method == Method::ceob ? (ceob_row(c.index) << SLF_CEOB_ROW_SHIFT) | ceob_col(c.index) : c.index;
      out.ranks[j][i] = (index & 0xFFFFu) | (std::uint32_t{half(c.value)} << 16);
    }
  prepare_dictionary(e, out);
  return out;
}

GLuint make_buffer(std::uint64_t bytes, const void* data) {
  GLuint b = 0;
  glCreateBuffers(1, &b);
  glNamedBufferStorage(b, static_cast<GLsizeiptr>(std::max<std::uint64_t>(bytes, 4)), data, GL_DYNAMIC_STORAGE_BIT);
  return b;
}

GLuint make_dictionary(const std::vector<std::uint16_t>& texels, int width, int height, int layers) {
  if (texels.empty()) return 0;
  GLuint t = 0;
  glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &t);
  glTextureStorage3D(t, 1, GL_R16F, width, height, layers);
  glTextureSubImage3D(t, 0, 0, 0, 0, width, height, layers, GL_RED, GL_HALF_FLOAT, texels.data());
  // Linear along both axes: along the direction axis this is the angular interpolation; along
  // the other the shader samples texel centres exactly (ceob.glsl), where linear is nearest.
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

struct ObjectBlock { // std140, SlfObject in shaders/decode/resources.glsl
  std::int32_t shape[3][4];
  std::int32_t counts[3][4];
  std::int32_t object[4];
};

} // namespace

GlResult<PreparedObject> prepare_object(const SlfObject& object) {
  PreparedObject out;
  out.name = object.name;
  out.placement = object.placement.kind;
  const std::string where = fmt::format("object '{}'", object.name);
  if (object.placement.kind == PlacementKind::texel_grid) {
    out.width = static_cast<int>(object.placement.width);
    out.height = static_cast<int>(object.placement.height);
    if (object.placement.lookup.empty())
      return GlResult<PreparedObject>::failure(where + ": a texel grid without a sample lookup (a format 1.0 asset): re-cook it");
    out.uv_set = static_cast<int>(object.placement.uv_set);
  }
  out.lookup = object.placement.lookup;
  for (int p = 0; p < 3; ++p) {
    auto plane = prepare_plane(object.planes[p], fmt::format("{} plane {}", where, kPlaneNames[p]));
    if (!plane) return GlResult<PreparedObject>::failure(plane.error());
    out.planes[p] = std::move(plane).value();
    out.asset_bytes += object.planes[p].metrics.bytes;
  }
  return out;
}

GpuObject::GpuObject(GpuObject&& o) noexcept { *this = std::move(o); }

GpuObject& GpuObject::operator=(GpuObject&& o) noexcept {
  if (this != &o) {
    release();
    planes_ = o.planes_;
    placement_ = o.placement_;
    width_ = o.width_;
    height_ = o.height_;
    uv_set_ = o.uv_set_;
    vertex_lookup_ = std::move(o.vertex_lookup_);
    lookup_ = o.lookup_;
    ubo_ = o.ubo_;
    asset_bytes_ = o.asset_bytes_;
    lookup_bytes_ = o.lookup_bytes_;
    o.planes_ = {};
    o.lookup_ = o.ubo_ = 0;
  }
  return *this;
}

GpuObject::~GpuObject() { release(); }

void GpuObject::release() {
  for (Plane& p : planes_) {
    GLuint buffers[] = {p.info, p.coefficients};
    glDeleteBuffers(2, buffers);
    GLuint textures[] = {p.dict_a, p.dict_b};
    glDeleteTextures(2, textures);
    p = {};
  }
  if (lookup_ != 0) glDeleteTextures(1, &lookup_);
  if (ubo_ != 0) glDeleteBuffers(1, &ubo_);
  lookup_ = ubo_ = 0;
}

GlResult<GpuObject> GpuObject::create(const PreparedObject& object, bool all_layers) {
  const std::string where = fmt::format("object '{}'", object.name);
  GLint max_layers = 0, max_block = 0, max_size = 0;
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
  glGetIntegerv(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &max_block);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  GpuObject out;
  out.placement_ = object.placement;
  out.width_ = object.width;
  out.height_ = object.height;
  out.uv_set_ = object.uv_set;
  if (object.placement == PlacementKind::vertex) out.vertex_lookup_ = object.lookup;
  out.asset_bytes_ = object.asset_bytes;
  for (int p = 0; p < 3; ++p) {
    const PreparedPlane& pp = object.planes[p];
    const std::string at = fmt::format("{} plane {}", where, kPlaneNames[p]);
    const int layers = std::max(pp.a_layers, pp.b_layers);
    if (layers > max_layers)
      return GlResult<GpuObject>::failure(fmt::format("{}: {} dictionary layers exceed GL_MAX_ARRAY_TEXTURE_LAYERS = {}",
                                                      at, layers, max_layers));
    const std::uint64_t coefficient_bytes = 4ull * pp.n * pp.layers;
    if (coefficient_bytes > static_cast<std::uint64_t>(static_cast<unsigned>(max_block)))
      return GlResult<GpuObject>::failure(fmt::format(
          "{}: {} bytes of coefficient layers exceed GL_MAX_SHADER_STORAGE_BLOCK_SIZE = {}", at, coefficient_bytes, max_block));
    Plane& g = out.planes_[p];
    g.method = pp.method;
    g.m1 = pp.m1;
    g.m2 = pp.m2;
    g.subsample = pp.subsample;
    g.atoms = pp.atoms;
    g.clusters = pp.clusters;
    g.layers = pp.layers;
    g.n = pp.n;
    g.info = make_buffer(4ull * pp.info.size(), pp.info.data());
    g.coefficients = make_buffer(coefficient_bytes, nullptr);
    g.dict_a = make_dictionary(pp.dict_a, pp.a_width, pp.a_height, pp.a_layers);
    g.dict_b = make_dictionary(pp.dict_b, pp.b_width, pp.b_height, pp.b_layers);
    g.base_bytes = 4ull * pp.info.size() + 2ull * (pp.dict_a.size() + pp.dict_b.size());
    g.layer_bytes = 4ull * pp.n;
  }
  if (object.placement == PlacementKind::texel_grid) {
    if (object.width > max_size || object.height > max_size)
      return GlResult<GpuObject>::failure(
          fmt::format("{}: a {}x{} texel grid exceeds GL_MAX_TEXTURE_SIZE = {}", where, object.width, object.height, max_size));
    glCreateTextures(GL_TEXTURE_2D, 1, &out.lookup_);
    glTextureStorage2D(out.lookup_, 1, GL_R32I, object.width, object.height);
    glTextureSubImage2D(out.lookup_, 0, 0, 0, object.width, object.height, GL_RED_INTEGER, GL_INT, object.lookup.data());
    glTextureParameteri(out.lookup_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(out.lookup_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    out.lookup_bytes_ = 4ull * object.lookup.size();
  }
  out.ubo_ = make_buffer(sizeof(ObjectBlock), nullptr);
  if (all_layers)
    for (int p = 0; p < 3; ++p)
      for (std::uint32_t j = 0; j < object.planes[p].layers; ++j) out.upload_layer(object, p, j);
  return out;
}

std::uint64_t GpuObject::upload_layer(const PreparedObject& object, int plane, std::uint32_t layer, UploadRing* ring) {
  Plane& g = planes_[plane];
  if (layer != g.resident || layer >= g.layers) return 0; // in order, once
  const std::vector<std::uint32_t>& words = object.planes[plane].ranks[layer];
  const std::uint64_t offset = 4ull * layer * g.n;
  if (ring == nullptr || !ring->upload(g.coefficients, offset, std::as_bytes(std::span(words))))
    glNamedBufferSubData(g.coefficients, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(4ull * g.n), words.data());
  ++g.resident;
  return 4ull * g.n;
}

bool GpuObject::fully_resident() const {
  return std::all_of(planes_.begin(), planes_.end(), [](const Plane& p) { return p.resident == p.layers; });
}

void GpuObject::bind(int lod_level) const {
  ObjectBlock block{};
  for (int p = 0; p < 3; ++p) {
    const Plane& g = planes_[p];
    block.shape[p][0] = g.m1;
    block.shape[p][1] = g.m2;
    block.shape[p][2] = g.subsample;
    block.shape[p][3] = static_cast<std::int32_t>(g.atoms);
    block.counts[p][0] = static_cast<std::int32_t>(g.n);
    block.counts[p][1] = static_cast<std::int32_t>(g.resident);
    block.counts[p][2] = static_cast<std::int32_t>(lod_coefficients(g.layers, lod_level));
    block.counts[p][3] = static_cast<std::int32_t>(g.clusters);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SLF_BINDING_INFO_Y + p, g.info);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, SLF_BINDING_COEFF_Y + p, g.coefficients);
    glBindTextureUnit(SLF_UNIT_DICT_A_Y + p, g.dict_a);
    glBindTextureUnit(SLF_UNIT_DICT_B_Y + p, g.dict_b);
  }
  block.object[0] = static_cast<std::int32_t>(planes_[0].method);
  block.object[1] = static_cast<std::int32_t>(placement_);
  block.object[2] = width_;
  block.object[3] = height_;
  glNamedBufferSubData(ubo_, 0, sizeof(block), &block);
  glBindBufferBase(GL_UNIFORM_BUFFER, SLF_UBO_OBJECT, ubo_);
  glBindTextureUnit(SLF_UNIT_LOOKUP, lookup_);
}

double GpuObject::texels_across() const {
  if (placement_ == PlacementKind::vertex) return std::sqrt(static_cast<double>(vertex_lookup_.size()));
  return static_cast<double>(std::max(width_, height_));
}

int GpuObject::lod_levels() const {
  int levels = 1;
  for (const Plane& p : planes_) levels = std::max(levels, lod_level_count(p.layers));
  return levels;
}

int GpuObject::resident_lod(int lod_level) const {
  int level = std::max(lod_level, 0);
  const auto resident_enough = [&](int l) {
    for (const Plane& p : planes_)
      if (p.layers > 0 && lod_coefficients(p.layers, l) > p.resident) return false;
    return true;
  };
  while (level < lod_levels() - 1 && !resident_enough(level)) ++level;
  return level;
}

GpuMemory GpuObject::memory() const {
  GpuMemory m;
  m.resident = m.total = lookup_bytes_ + sizeof(ObjectBlock);
  for (const Plane& p : planes_) {
    m.resident += p.base_bytes + p.layer_bytes * p.resident;
    m.total += p.base_bytes + p.layer_bytes * p.layers;
    m.coefficients += p.layer_bytes * p.layers;
  }
  return m;
}

} // namespace slf::gl
