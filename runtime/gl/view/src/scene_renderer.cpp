// SPDX-License-Identifier: Apache-2.0
#include "slf/view/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "slf/core/lod.h"

namespace slf::view {
namespace {

// Interleaved vertex: position, normal, tangent (w = 0 where none), TEXCOORD_0, TEXCOORD_1,
// barycentric corner. The triangle's three vertex HRDFs live in a second buffer.
struct Vertex {
  glm::vec3 position, normal;
  glm::vec4 tangent;
  glm::vec2 uv0, uv1;
  glm::vec3 bary;
};

void attribute(GLuint vao, GLuint index, GLint size, GLuint offset) {
  glEnableVertexArrayAttrib(vao, index);
  glVertexArrayAttribFormat(vao, index, size, GL_FLOAT, GL_FALSE, offset);
  glVertexArrayAttribBinding(vao, index, 0);
}

} // namespace

// ---- render target -------------------------------------------------------------------------

gl::GlResult<RenderTarget> RenderTarget::create(int width, int height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    return gl::GlResult<RenderTarget>::failure(fmt::format("render target {}x{}: out of range [1, 16384] per side", width, height));
  RenderTarget t;
  t.width_ = width;
  t.height_ = height;
  glCreateTextures(GL_TEXTURE_2D, 1, &t.color_);
  glTextureStorage2D(t.color_, 1, GL_RGBA32F, width, height);
  glTextureParameteri(t.color_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(t.color_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glCreateRenderbuffers(1, &t.depth_);
  glNamedRenderbufferStorage(t.depth_, GL_DEPTH_COMPONENT32F, width, height);
  glCreateFramebuffers(1, &t.fbo_);
  glNamedFramebufferTexture(t.fbo_, GL_COLOR_ATTACHMENT0, t.color_, 0);
  glNamedFramebufferRenderbuffer(t.fbo_, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth_);
  if (glCheckNamedFramebufferStatus(t.fbo_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    return gl::GlResult<RenderTarget>::failure("render target: the RGBA32F framebuffer is incomplete");
  return t;
}

RenderTarget::RenderTarget(RenderTarget&& o) noexcept { *this = std::move(o); }

RenderTarget& RenderTarget::operator=(RenderTarget&& o) noexcept {
  if (this != &o) {
    this->~RenderTarget();
    fbo_ = std::exchange(o.fbo_, 0);
    color_ = std::exchange(o.color_, 0);
    depth_ = std::exchange(o.depth_, 0);
    width_ = o.width_;
    height_ = o.height_;
  }
  return *this;
}

RenderTarget::~RenderTarget() {
  if (fbo_ != 0) glDeleteFramebuffers(1, &fbo_);
  if (color_ != 0) glDeleteTextures(1, &color_);
  if (depth_ != 0) glDeleteRenderbuffers(1, &depth_);
  fbo_ = color_ = depth_ = 0;
}

cook::RgbImage RenderTarget::read() const {
  std::vector<glm::vec4> rgba(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
  glGetTextureImage(color_, 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(rgba.size() * sizeof(glm::vec4)), rgba.data());
  cook::RgbImage image;
  image.width = width_;
  image.height = height_;
  image.pixels.resize(rgba.size());
  for (int y = 0; y < height_; ++y) // GL's row 0 is the bottom; the image's is the top
    for (int x = 0; x < width_; ++x)
      image.at(x, y) = glm::vec3(rgba[static_cast<std::size_t>(height_ - 1 - y) * width_ + x]);
  return image;
}

// ---- renderer --------------------------------------------------------------------------------

gl::GlResult<SceneRenderer> SceneRenderer::create(const CookedScene& scene) {
  SceneRenderer r;
  r.scene_ = &scene;
  r.lo_ = glm::vec3(INFINITY);
  r.hi_ = glm::vec3(-INFINITY);
  // One de-indexed triangle list into its buffers and vertex array (attribute locations of
  // shaders/slf_material.vert; location 5, the vertex HRDFs, comes from its own buffer).
  const auto upload = [](Mesh& m, const std::vector<Vertex>& vertices) {
    m.vertices = static_cast<GLsizei>(vertices.size());
    glCreateBuffers(1, &m.vbo);
    glNamedBufferStorage(m.vbo, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(), 0);
    const std::vector<glm::ivec3> none(vertices.size(), glm::ivec3(-1));
    glCreateBuffers(1, &m.hrdf_vbo);
    glNamedBufferStorage(m.hrdf_vbo, static_cast<GLsizeiptr>(none.size() * sizeof(glm::ivec3)), none.data(),
                         GL_DYNAMIC_STORAGE_BIT);
    glCreateVertexArrays(1, &m.vao);
    glVertexArrayVertexBuffer(m.vao, 0, m.vbo, 0, sizeof(Vertex));
    attribute(m.vao, 0, 3, offsetof(Vertex, position));
    attribute(m.vao, 1, 3, offsetof(Vertex, normal));
    attribute(m.vao, 2, 4, offsetof(Vertex, tangent));
    attribute(m.vao, 3, 2, offsetof(Vertex, uv0));
    attribute(m.vao, 4, 2, offsetof(Vertex, uv1));
    attribute(m.vao, 6, 3, offsetof(Vertex, bary));
    glVertexArrayVertexBuffer(m.vao, 1, m.hrdf_vbo, 0, sizeof(glm::ivec3));
    glEnableVertexArrayAttrib(m.vao, 5);
    glVertexArrayAttribIFormat(m.vao, 5, 3, GL_INT, 0);
    glVertexArrayAttribBinding(m.vao, 5, 1);
  };
  for (std::size_t mi = 0; mi < scene.scene.meshes.size(); ++mi) {
    const auto& prims = scene.scene.meshes[mi].primitives;
    for (std::size_t pi = 0; pi < prims.size(); ++pi) {
      const cook::Primitive& p = prims[pi];
      if (p.indices.empty()) continue;
      Mesh m;
      m.object = scene.bindings[mi][pi].object;
      m.mesh = static_cast<int>(mi);
      m.primitive = static_cast<int>(pi);
      m.has_tangent = !p.tangents.empty();
      const cook::Material& mat = scene.scene.materials[static_cast<std::size_t>(p.material)];
      m.base_color = mat.base_color_factor;
      m.emission = mat.emission();
      std::vector<Vertex> vertices;
      vertices.reserve(p.indices.size());
      for (std::size_t k = 0; k < p.indices.size(); ++k) {
        const std::uint32_t v = p.indices[k];
        Vertex out{};
        out.position = p.positions[v];
        out.normal = p.normals[v];
        out.tangent = m.has_tangent ? p.tangents[v] : glm::vec4(0.0f);
        if (!p.texcoord0.empty()) out.uv0 = p.texcoord0[v];
        if (!p.texcoord1.empty()) out.uv1 = p.texcoord1[v];
        out.bary = glm::vec3(k % 3 == 0, k % 3 == 1, k % 3 == 2);
        vertices.push_back(out);
        r.lo_ = glm::min(r.lo_, out.position);
        r.hi_ = glm::max(r.hi_, out.position);
      }
      if (m.object >= 0) {
        const auto o = static_cast<std::size_t>(m.object);
        if (r.object_bounds_.size() <= o) r.object_bounds_.resize(o + 1);
        for (const glm::vec3& q : p.positions) {
          r.object_bounds_[o].lo = glm::min(r.object_bounds_[o].lo, q);
          r.object_bounds_[o].hi = glm::max(r.object_bounds_[o].hi, q);
        }
      }
      upload(m, vertices);
      r.meshes_.push_back(m);
    }
  }
  // Spherical lights (point lights with a radius) are surfaces a camera sees, as slf-render's
  // path tracer sees them: uniform radiance color * intensity / (pi r^2) (trace/lights.h).
  for (const cook::PunctualLight& light : scene.scene.lights) {
    if (light.type != cook::LightType::point || !(light.radius > 0.0f)) continue;
    constexpr int kRings = 12, kSegments = 24;
    const auto at = [&](int ring, int seg) {
      const float theta = std::numbers::pi_v<float> * static_cast<float>(ring) / kRings;
      const float phi = 2.0f * std::numbers::pi_v<float> * static_cast<float>(seg) / kSegments;
      Vertex v{};
      v.normal = glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
      v.position = light.position + light.radius * v.normal;
      return v;
    };
    std::vector<Vertex> vertices;
    for (int ring = 0; ring < kRings; ++ring)
      for (int seg = 0; seg < kSegments; ++seg)
        for (const auto& [dr, ds] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}}) vertices.push_back(at(ring + dr, seg + ds));
    Mesh m;
    m.base_color = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    m.emission = light.color * light.intensity / (std::numbers::pi_v<float> * light.radius * light.radius);
    upload(m, vertices);
    r.meshes_.push_back(m);
  }
  return r;
}

SceneRenderer::SceneRenderer(SceneRenderer&& o) noexcept { *this = std::move(o); }

SceneRenderer& SceneRenderer::operator=(SceneRenderer&& o) noexcept {
  if (this != &o) {
    release();
    scene_ = o.scene_;
    meshes_ = std::move(o.meshes_);
    o.meshes_.clear();
    object_bounds_ = std::move(o.object_bounds_);
    drawn_lods_ = std::move(o.drawn_lods_);
    lo_ = o.lo_;
    hi_ = o.hi_;
  }
  return *this;
}

SceneRenderer::~SceneRenderer() { release(); }

void SceneRenderer::release() {
  for (Mesh& m : meshes_) {
    glDeleteVertexArrays(1, &m.vao);
    GLuint b[] = {m.vbo, m.hrdf_vbo};
    glDeleteBuffers(2, b);
  }
  meshes_.clear();
}

void SceneRenderer::set_vertex_hrdfs(Mesh& m, const gl::GpuObject& object) const {
  const cook::Primitive& p = scene_->scene.meshes[static_cast<std::size_t>(m.mesh)].primitives[static_cast<std::size_t>(m.primitive)];
  const std::uint64_t offset = scene_->bindings[static_cast<std::size_t>(m.mesh)][static_cast<std::size_t>(m.primitive)].vertex_offset;
  const std::vector<std::int32_t>& lookup = object.vertex_lookup();
  const auto hrdf = [&](std::uint32_t v) { return offset + v < lookup.size() ? lookup[offset + v] : -1; };
  std::vector<glm::ivec3> ids(static_cast<std::size_t>(m.vertices));
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
    const glm::ivec3 tri(hrdf(p.indices[t]), hrdf(p.indices[t + 1]), hrdf(p.indices[t + 2]));
    ids[t] = ids[t + 1] = ids[t + 2] = tri;
  }
  glNamedBufferSubData(m.hrdf_vbo, 0, static_cast<GLsizeiptr>(ids.size() * sizeof(glm::ivec3)), ids.data());
  m.hrdfs_set = true;
}

gl::GlResult<bool> SceneRenderer::draw(const RenderTarget& target, const cook::PinholeCamera& camera,
                                       const gl::AssetStreamer& stream, gl::MaterialLibrary& materials,
                                       const DrawOptions& options) {
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer());
  glViewport(0, 0, target.width(), target.height());
  const float clear[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  glClearNamedFramebufferfv(target.framebuffer(), GL_COLOR, 0, clear);
  const float one = 1.0f;
  glClearNamedFramebufferfv(target.framebuffer(), GL_DEPTH, 0, &one);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  // The camera of slf-render (import/camera.h): pixel centres, row 0 at the top, the same fov.
  const glm::vec3 centre = 0.5f * (lo_ + hi_);
  const float radius = std::max(0.5f * glm::length(hi_ - lo_), 1e-3f);
  const float distance = glm::length(camera.position - centre);
  const float near_plane = std::max(1e-4f * radius, (distance - radius) * 0.5f);
  const float far_plane = distance + 2.0f * radius;
  const glm::mat4 proj = glm::perspective(camera.vertical_fov, static_cast<float>(target.width()) / static_cast<float>(target.height()),
                                          near_plane, far_plane);
  const glm::mat4 view = glm::lookAt(camera.position, camera.look_at, camera.up);
  const glm::mat4 view_proj = proj * view;
  materials.bind_sh_table();

  // Each object's level, as a mip level is picked: its sample grid across against the pixels
  // its bounding sphere covers (the projected diameter), then no finer than what is resident.
  drawn_lods_.assign(stream.object_count(), -1);
  const float pixels_per_unit = static_cast<float>(target.height()) / (2.0f * std::tan(0.5f * camera.vertical_fov));
  for (std::uint32_t o = 0; o < stream.object_count() && options.slf; ++o) {
    const gl::GpuObject* object = stream.object(o);
    if (object == nullptr || o >= object_bounds_.size()) continue;
    int level = 0;
    if (options.lod_level) {
      level = *options.lod_level;
    } else {
      const Bounds& b = object_bounds_[o];
      const float r = 0.5f * glm::length(b.hi - b.lo);
      const float d = glm::dot(0.5f * (b.lo + b.hi) - camera.position, glm::normalize(camera.look_at - camera.position));
      const double pixels = d + r <= 0.0f ? 0.0 : d <= r ? 1e30 : 2.0 * r * pixels_per_unit / d;
      level = choose_lod_level(object->texels_across(), pixels, options.lod_bias, object->lod_levels());
    }
    drawn_lods_[o] = object->resident_lod(level);
  }
  GLuint current = 0;
  for (Mesh& m : meshes_) {
    const gl::GpuObject* object = options.slf && m.object >= 0 ? stream.object(static_cast<std::uint32_t>(m.object)) : nullptr;
    // The fallback needs no decode: any program does, CPCA's is the quickest to build.
    auto program = materials.material(object ? object->method() : Method::cpca);
    if (!program) return gl::GlResult<bool>::failure(program.error());
    const gl::Program& prog = *program.value();
    if (prog.id() != current) {
      glUseProgram(prog.id());
      current = prog.id();
    }
    glUniformMatrix4fv(prog.uniform("slf_view_proj"), 1, GL_FALSE, glm::value_ptr(view_proj));
    glUniform3fv(prog.uniform("slf_eye"), 1, glm::value_ptr(camera.position));
    glUniform1i(prog.uniform("slf_has_slf"), object != nullptr);
    glUniform1i(prog.uniform("slf_has_tangent"), m.has_tangent && !options.ignore_tangents);
    glUniform1i(prog.uniform("slf_texel_mode"), options.texel_mode);
    glUniform1i(prog.uniform("slf_debug_view"), options.debug_view);
    const int lod = object != nullptr ? drawn_lods_[static_cast<std::size_t>(m.object)] : 0;
    glUniform1i(prog.uniform("slf_lod_level"), lod);
    glUniform4fv(prog.uniform("slf_base_color"), 1, glm::value_ptr(m.base_color));
    glUniform1i(prog.uniform("slf_has_base_texture"), 0);
    glUniform3fv(prog.uniform("slf_emission"), 1, glm::value_ptr(m.emission));
    if (object != nullptr) {
      glUniform1i(prog.uniform("slf_uv_set"), object->uv_set());
      if (object->placement() == PlacementKind::vertex && !m.hrdfs_set) set_vertex_hrdfs(m, *object);
      object->bind(lod);
    }
    glBindVertexArray(m.vao);
    glDrawArrays(GL_TRIANGLES, 0, m.vertices);
  }
  glBindVertexArray(0);
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) return gl::GlResult<bool>::failure(fmt::format("drawing the scene: GL error 0x{:x}", error));
  return true;
}

} // namespace slf::view
