// SPDX-License-Identifier: Apache-2.0
// Draws a cooked scene with its surface light fields: each primitive of an object that is on
// the GPU with the SLF material of the asset's method, every other one with its glTF material
// (the fallback), into a linear-radiance framebuffer. What slf-view and the editor's views draw;
// an engine does the same with its own meshes and the decode includes (docs/runtime.md).
// Needs a current OpenGL 4.5 core context; the GL thread only.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <epoxy/gl.h>

#include "slf/cook/import/camera.h"
#include "slf/cook/render/image_io.h"
#include "slf/gl/material.h"
#include "slf/gl/streamer.h"
#include "slf/view/cooked_scene.h"
#include "slf_layout.h"

namespace slf::view {

struct DrawOptions {
  // The LOD level every object draws at; unset, each object's level is chosen from its size on
  // screen like a mip level (slf::choose_lod_level), shifted by lod_bias. Either way an object
  // draws no finer than its resident layers allow (GpuObject::resident_lod).
  std::optional<int> lod_level;
  float lod_bias = 0.0f;
  // Texel placement: the four nearest texels' HRDFs, bilinearly (four decodes), or the
  // nearest's. Bilinear by default: on the content scene it gains up to 1.2 dB of image PSNR
  // and removes the texel blocks, and bilinear two LOD levels coarser beats nearest at full
  // detail in the same time or less (docs/runtime.md, "Texel mode").
  int texel_mode = SLF_TEXEL_BILINEAR;
  int debug_view = SLF_VIEW_RADIANCE;     // SLF_VIEW_*
  bool slf = true;                        // false: every object with its glTF material
  // Frames from the normal alone, ignoring the stored tangents (to show what a renderer that
  // derives other tangents gets: the tangent-frame test compares the two).
  bool ignore_tangents = false;
};

// A linear-radiance render target with depth, read back as an RgbImage (row 0 at the top).
class RenderTarget {
public:
  static gl::GlResult<RenderTarget> create(int width, int height); // 1..16384 per side
  RenderTarget(RenderTarget&&) noexcept;
  RenderTarget& operator=(RenderTarget&&) noexcept;
  ~RenderTarget();
  GLuint framebuffer() const { return fbo_; }
  GLuint color() const { return color_; }
  int width() const { return width_; }
  int height() const { return height_; }
  cook::RgbImage read() const;

private:
  RenderTarget() = default;
  GLuint fbo_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
};

class SceneRenderer {
public:
  // Uploads the scene's meshes (de-indexed: each triangle's vertices carry its three vertex
  // HRDFs for vertex placement, filled in once the object is on the GPU) and a sphere for each
  // spherical light, drawn with its radiance as the path tracer sees it. `scene` must outlive
  // the renderer.
  static gl::GlResult<SceneRenderer> create(const CookedScene& scene);
  SceneRenderer(SceneRenderer&&) noexcept;
  SceneRenderer& operator=(SceneRenderer&&) noexcept;
  ~SceneRenderer();

  // Draws into `target` (cleared to black) from `camera`; objects come from `stream` (those not
  // on the GPU yet draw their glTF material). Errors are shader build failures.
  gl::GlResult<bool> draw(const RenderTarget& target, const cook::PinholeCamera& camera, const gl::AssetStreamer& stream,
                          gl::MaterialLibrary& materials, const DrawOptions& options);

  glm::vec3 bounds_lo() const { return lo_; }
  glm::vec3 bounds_hi() const { return hi_; }
  // The LOD level each asset object drew at in the last draw (-1: not drawn with its SLF).
  const std::vector<int>& drawn_lods() const { return drawn_lods_; }

private:
  struct Mesh {
    GLuint vao = 0, vbo = 0, hrdf_vbo = 0;
    GLsizei vertices = 0;
    int object = -1, mesh = 0, primitive = 0;
    bool has_tangent = false;
    bool hrdfs_set = false; // vertex placement: the HRDF attribute holds the object's lookup
    glm::vec4 base_color{1.0f};
    glm::vec3 emission{0.0f};
  };
  SceneRenderer() = default;
  void release();
  void set_vertex_hrdfs(Mesh& m, const gl::GpuObject& object) const;
  struct Bounds {
    glm::vec3 lo{INFINITY}, hi{-INFINITY};
  };
  const CookedScene* scene_ = nullptr;
  std::vector<Mesh> meshes_;
  std::vector<Bounds> object_bounds_; // per asset object, of its primitives
  std::vector<int> drawn_lods_;
  glm::vec3 lo_{0.0f}, hi_{0.0f};
};

} // namespace slf::view
