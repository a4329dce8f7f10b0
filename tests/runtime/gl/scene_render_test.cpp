// SPDX-License-Identifier: Apache-2.0
// A rendered view of a cooked scene agrees with the CPU reference decode along the same camera
// rays: for each pixel, the ray through its centre hits the scene (Embree, on the cooked
// scene's own geometry), the hit's frame and view direction pick the HRDF point, and the C++
// reference decoders give the radiance the shader must have drawn. Also: frames derived any
// other way than the stored tangents differ measurably (the runtime must use the bake's
// frames), and streaming draws coarse layers first and all of them at the end.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "cooker/import/gltf_test_util.h"
#include "cooked_test_scene.h"
#include "gl_test_util.h"
#include "slf/cook/cook/cook.h"
#include "slf/cook/trace/embree_scene.h"
#include "slf/core/lod.h"
#include "slf/decode/decode.h"
#include "slf/format/slf_reader.h"
#include "slf/math/concentric_map.h"
#include "slf/math/sh_basis.h"
#include "slf/math/tangent_frame.h"
#include "slf/math/ycbcr.h"
#include "slf/view/scene_renderer.h"

namespace slf::view {
namespace {

namespace fs = std::filesystem;
using testing::SceneRenderTest;

// The radiance the shader must draw at `hit` seen from `eye`, by the C++ reference decoders:
// the nearest texel's (texel grid) or the barycentric blend of the three vertex HRDFs (vertex
// placement), bilinear between direction cells as the textures filter.
glm::vec3 reference_radiance(const SlfObject& o, const cook::SurfaceHit& hit, glm::vec3 eye, const CookedScene& cs,
                             bool ignore_tangents, bool bilinear) {
  const TangentFrame f = hit.has_tangent && !ignore_tangents ? frame_from_normal_tangent(hit.normal, hit.tangent)
                                                             : frame_from_normal(hit.normal);
  const glm::vec3 w = f.to_local(glm::normalize(eye - hit.position));
  const glm::vec2 square = hemisphere_to_square(w);
  const auto decode = [&](int i) {
    glm::vec3 ycc;
    for (int p = 0; p < 3; ++p) {
      const EncodedPlane& e = o.planes[p].encoded;
      if (e.method == Method::sh) { // the series at the direction itself
        std::vector<double> basis(e.atoms);
        sh_eval(glm::normalize(w), basis);
        double v = 0.0;
        for (std::uint64_t j = e.coefficient_offset[i]; j < e.coefficient_offset[i + 1]; ++j)
          v += static_cast<double>(e.coefficients[j].value) * basis[e.coefficients[j].index];
        ycc[p] = static_cast<float>(v);
        continue;
      }
      const glm::vec2 c = square * glm::vec2(e.m1, e.m2) - 0.5f;
      const int a0 = static_cast<int>(std::floor(c.x)), b0 = static_cast<int>(std::floor(c.y));
      const float fa = c.x - a0, fb = c.y - b0;
      float v = 0.0f;
      for (int da = 0; da < 2; ++da)
        for (int db = 0; db < 2; ++db)
          v += (da ? fa : 1 - fa) * (db ? fb : 1 - fb) *
               decode_sample(e, static_cast<std::size_t>(i), std::clamp(a0 + da, 0, e.m1 - 1), std::clamp(b0 + db, 0, e.m2 - 1));
      ycc[p] = v;
    }
    return ycbcr_to_rgb(ycc);
  };
  if (o.placement.kind == PlacementKind::texel_grid && bilinear) {
    // The four texels around the point, weighted bilinearly; uncovered ones drop out and the
    // rest renormalise (as slf_material.frag does).
    const glm::ivec2 size(o.placement.width, o.placement.height);
    const glm::vec2 c = hit.uv[o.placement.uv_set] * glm::vec2(size) - 0.5f;
    const glm::ivec2 base(static_cast<int>(std::floor(c.x)), static_cast<int>(std::floor(c.y)));
    const glm::vec2 f = c - glm::vec2(base);
    glm::vec3 sum(0.0f);
    float total = 0.0f;
    for (int k = 0; k < 4; ++k) {
      const glm::ivec2 off(k & 1, k >> 1);
      const glm::ivec2 at = glm::clamp(base + off, glm::ivec2(0), size - 1);
      const int i = o.placement.lookup[static_cast<std::size_t>(at.y) * o.placement.width + at.x];
      const float wk = (off.x ? f.x : 1.0f - f.x) * (off.y ? f.y : 1.0f - f.y);
      if (i < 0 || wk <= 0.0f) continue;
      sum += wk * decode(i);
      total += wk;
    }
    return total > 0.0f ? sum / total : glm::vec3(-1.0f);
  }
  if (o.placement.kind == PlacementKind::texel_grid) {
    const glm::vec2 t = hit.uv[o.placement.uv_set] * glm::vec2(o.placement.width, o.placement.height);
    const int x = std::clamp(static_cast<int>(std::floor(t.x)), 0, static_cast<int>(o.placement.width) - 1);
    const int y = std::clamp(static_cast<int>(std::floor(t.y)), 0, static_cast<int>(o.placement.height) - 1);
    const int i = o.placement.lookup[static_cast<std::size_t>(y) * o.placement.width + x];
    return i < 0 ? glm::vec3(-1.0f) : decode(i);
  }
  const cook::Primitive& prim = cs.scene.meshes[hit.mesh].primitives[hit.primitive];
  const std::uint64_t offset = cs.bindings[hit.mesh][hit.primitive].vertex_offset;
  const float bary[3] = {1.0f - hit.barycentric.x - hit.barycentric.y, hit.barycentric.x, hit.barycentric.y};
  glm::vec3 sum(0.0f);
  float total = 0.0f;
  for (int k = 0; k < 3; ++k) {
    const int i = o.placement.lookup[offset + prim.indices[3 * hit.triangle + k]];
    if (i >= 0) {
      sum += bary[k] * decode(i);
      total += bary[k];
    }
  }
  return total > 0.0f ? sum / total : glm::vec3(-1.0f);
}

struct Comparison {
  double mean_error = 0.0, max_value = 0.0;
  int pixels = 0, mismatches = 0;
};

// `lod`: the level every object drew at; the reference decodes the same prefix of coefficients.
Comparison compare_view(const CookedScene& cs, const cook::RgbImage& image, const cook::PinholeCamera& cam,
                        bool ignore_tangents, int lod = 0, bool bilinear = false) {
  auto asset = load_asset(cs.slf);
  EXPECT_TRUE(asset) << (asset ? "" : asset.error().message());
  for (SlfObject& o : asset.value().objects)
    for (auto& plane : o.planes) plane.encoded = truncate_to_lod(plane.encoded, lod_coefficients(lod_budget(plane.encoded), lod));
  const cook::EmbreeScene geometry(cs.scene);
  const glm::vec3 w = glm::normalize(cam.look_at - cam.position);
  const glm::vec3 u = glm::normalize(glm::cross(w, cam.up)), v = glm::cross(u, w);
  const float th = std::tan(0.5f * cam.vertical_fov), aspect = static_cast<float>(image.width) / image.height;
  Comparison c;
  double sum = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float px = (2.0f * (x + 0.5f) / image.width - 1.0f) * th * aspect;
      const float py = (1.0f - 2.0f * (y + 0.5f) / image.height) * th;
      const auto hit = geometry.intersect({cam.position, glm::normalize(w + px * u + py * v)});
      if (!hit) continue;
      const PrimitiveBinding& b = cs.bindings[hit->mesh][hit->primitive];
      if (b.object < 0) continue;
      const glm::vec3 ref = reference_radiance(asset.value().objects[b.object], *hit, cam.position, cs, ignore_tangents, bilinear);
      if (ref.x < 0.0f) continue;
      const glm::vec3 got = image.at(x, y);
      const double err = glm::length(got - ref);
      sum += err;
      c.max_value = std::max(c.max_value, static_cast<double>(glm::length(ref)));
      ++c.pixels;
      // A pixel whose centre lies on another triangle than the rasteriser's (silhouettes, seams)
      // may legitimately differ: count them, bound their share.
      if (err > 1e-3 * std::max(1.0, static_cast<double>(glm::length(ref)))) ++c.mismatches;
    }
  c.mean_error = c.pixels ? sum / c.pixels : 0.0;
  return c;
}

cook::RgbImage render(const CookedScene& cs, const cook::PinholeCamera& cam, const DrawOptions& options, int w = 96, int h = 72,
                      std::vector<int>* lods = nullptr) {
  auto renderer = SceneRenderer::create(cs);
  EXPECT_TRUE(renderer) << (renderer ? "" : renderer.error());
  gl::AssetStreamer stream(cs.slf);
  stream.finish();
  auto target = RenderTarget::create(w, h);
  EXPECT_TRUE(target);
  gl::MaterialLibrary materials;
  auto drawn = renderer.value().draw(target.value(), cam, stream, materials, options);
  EXPECT_TRUE(drawn) << (drawn ? "" : drawn.error());
  if (lods) *lods = renderer.value().drawn_lods();
  return target.value().read();
}

// The reference above decodes the nearest texel: the renders it checks do too.
DrawOptions nearest() {
  DrawOptions o;
  o.texel_mode = SLF_TEXEL_NEAREST;
  return o;
}

cook::PinholeCamera test_camera() {
  cook::PinholeCamera c;
  c.position = {0.9f, 0.9f, 1.6f};
  c.look_at = {0.0f, 0.15f, 0.0f};
  c.vertical_fov = 0.9f;
  return c;
}

class SceneRenderEveryMethod : public SceneRenderTest, public ::testing::WithParamInterface<Method> {};

// The GPU's pixels are the CPU reference's along the same rays: all but the few pixels whose
// centre the rasteriser assigns to a neighbouring triangle or texel match to 1e-3 relative.
TEST_P(SceneRenderEveryMethod, RenderedViewMatchesTheCpuReferenceAlongTheSameRays) {
  SLF_REQUIRE_GL();
  auto cs = load_cooked_scene(cook(GetParam()));
  ASSERT_TRUE(cs) << cs.error();
  const cook::PinholeCamera cam = test_camera();
  const cook::RgbImage image = render(cs.value(), cam, nearest());
  const Comparison c = compare_view(cs.value(), image, cam, false);
  ASSERT_GT(c.pixels, 2000);
  EXPECT_LT(c.mismatches, c.pixels / 50) << c.mismatches << " of " << c.pixels << " pixels differ";
  EXPECT_LT(c.mean_error, 1e-3 * c.max_value) << "mean |GPU - CPU| " << c.mean_error;

  // Bilinear texels (the default): four decodes per fragment, blended as the reference blends.
  DrawOptions bilinear = nearest();
  bilinear.texel_mode = SLF_TEXEL_BILINEAR;
  const Comparison b = compare_view(cs.value(), render(cs.value(), cam, bilinear), cam, false, 0, true);
  ASSERT_GT(b.pixels, 2000);
  EXPECT_LT(b.mismatches, b.pixels / 50) << b.mismatches << " of " << b.pixels << " pixels differ (bilinear)";
  EXPECT_LT(b.mean_error, 1e-3 * b.max_value) << "mean |GPU - CPU| (bilinear) " << b.mean_error;
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, SceneRenderEveryMethod, ::testing::Values(Method::ceob, Method::cpca, Method::sh, Method::ksvd),
                         [](const auto& info) { return std::string(method_name(info.param)); });

// A mixed asset (slf-cook's per-object method): each object is drawn with its own method's
// program and matches the CPU reference of its own planes.
TEST_F(SceneRenderTest, AMixedAssetDrawsEachObjectWithItsOwnMethod) {
  SLF_REQUIRE_GL();
  auto cs = load_cooked_scene(cook(Method::ceob, {.box_method = Method::sh}));
  ASSERT_TRUE(cs) << cs.error();
  auto asset = load_asset(cs.value().slf);
  ASSERT_TRUE(asset);
  ASSERT_EQ(asset.value().objects.size(), 2u);
  EXPECT_EQ(asset.value().objects[0].planes[0].encoded.method, Method::ceob);
  EXPECT_EQ(asset.value().objects[1].planes[0].encoded.method, Method::sh);
  const cook::PinholeCamera cam = test_camera();
  const Comparison c = compare_view(cs.value(), render(cs.value(), cam, nearest()), cam, false);
  ASSERT_GT(c.pixels, 2000);
  EXPECT_LT(c.mismatches, c.pixels / 50) << c.mismatches << " of " << c.pixels << " pixels differ";
  EXPECT_LT(c.mean_error, 1e-3 * c.max_value) << "mean |GPU - CPU| " << c.mean_error;
}

// The runtime must decode in the bake's frames: the stored (generated) tangents match the CPU
// reference, while frames from the normal alone (what a renderer that derives its own
// tangents gets) differ measurably on the glossy floor.
TEST_F(SceneRenderTest, OnlyTheBakesTangentFramesMatchTheReference) {
  SLF_REQUIRE_GL();
  auto cs = load_cooked_scene(cook(Method::ceob));
  ASSERT_TRUE(cs) << cs.error();
  EXPECT_EQ(cs.value().scene.stats.generated_tangents, 0u); // the floor's come from the cooked glTF
  const cook::PinholeCamera cam = test_camera();
  const Comparison stored = compare_view(cs.value(), render(cs.value(), cam, nearest()), cam, false);
  DrawOptions other = nearest();
  other.ignore_tangents = true;
  const Comparison derived = compare_view(cs.value(), render(cs.value(), cam, other), cam, false);
  EXPECT_LT(stored.mean_error, 1e-3 * stored.max_value);
  EXPECT_GT(derived.mean_error, 10.0 * stored.mean_error) << "other frames should move the highlights";
  EXPECT_GT(derived.mismatches, stored.mismatches + stored.pixels / 10);
}

// LOD: a fixed level draws exactly the first ceil(T / 2^l) coefficients (the rendered view
// matches the reference decode of that prefix); unset, each object's level follows its size on
// screen like a mip level, and a bias shifts it.
TEST_F(SceneRenderTest, LodLevelsDrawTheirPrefixAndFollowTheScreenSize) {
  SLF_REQUIRE_GL();
  auto cs = load_cooked_scene(cook(Method::ceob));
  ASSERT_TRUE(cs) << cs.error();
  const cook::PinholeCamera cam = test_camera();
  DrawOptions fixed = nearest();
  fixed.lod_level = 1;
  std::vector<int> lods;
  const cook::RgbImage coarse = render(cs.value(), cam, fixed, 96, 72, &lods);
  EXPECT_EQ(lods, (std::vector<int>{1, 1}));
  const Comparison at1 = compare_view(cs.value(), coarse, cam, false, 1);
  EXPECT_LT(at1.mean_error, 1e-3 * at1.max_value);
  const Comparison vs0 = compare_view(cs.value(), coarse, cam, false, 0);
  EXPECT_GT(vs0.mean_error, 10.0 * at1.mean_error) << "level 1 must drop coefficients";

  // Near: the 8-texel floor covers far more than 8 pixels: level 0 for both objects.
  render(cs.value(), cam, nearest(), 96, 72, &lods);
  EXPECT_EQ(lods, (std::vector<int>{0, 0}));
  // Far (the floor's 2.8 m diagonal on about 3 pixels of 72): coarser levels, and a bias adds one
  // (up to the coarsest).
  cook::PinholeCamera far = cam;
  far.position = cam.look_at + 60.0f * (cam.position - cam.look_at);
  std::vector<int> far_lods, biased;
  render(cs.value(), far, {}, 96, 72, &far_lods);
  EXPECT_GE(far_lods[0], 1);
  DrawOptions bias;
  bias.lod_bias = -8.0f;
  render(cs.value(), far, bias, 96, 72, &biased);
  EXPECT_EQ(biased, (std::vector<int>{0, 0}));
}

// Streaming: with a budget of one layer per frame only the coarse layers are resident after
// the first update (what draws is the coarse level), and every layer after streaming finishes.
TEST_F(SceneRenderTest, StreamingGoesCoarseFirstAndEndsComplete) {
  SLF_REQUIRE_GL();
  auto cs = load_cooked_scene(cook(Method::ceob));
  ASSERT_TRUE(cs) << cs.error();
  gl::AssetStreamer stream(cs.value().slf, {.frame_budget = 1});
  // Wait for the loader to have prepared both objects, then one budgeted frame.
  gl::StreamStats stats;
  for (int i = 0; i < 2000 && !stream.stats().loading_done; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    stream.update();
  }
  stats = stream.stats();
  ASSERT_TRUE(stats.loading_done);
  ASSERT_EQ(stats.objects.size(), 2u);
  for (const gl::ObjectStreamStats& o : stats.objects) {
    EXPECT_TRUE(o.error.empty()) << o.error;
    EXPECT_LT(o.resident_layers, o.layers) << o.name << ": a 1-byte budget uploads at most one layer per frame";
    EXPECT_LT(o.resident, o.wanted);
  }
  // What draws meanwhile is the finest level the resident layers hold in full: once every
  // plane has its first layer (one layer per frame, coarse first), a coarse level.
  const auto all_have_a_layer = [&] {
    for (std::uint32_t i = 0; i < stream.object_count(); ++i)
      for (int p = 0; p < 3; ++p)
        if (stream.object(i) == nullptr || stream.object(i)->resident_layers(p) == 0) return false;
    return true;
  };
  for (int frame = 0; frame < 6 && !all_have_a_layer(); ++frame) stream.update();
  ASSERT_TRUE(all_have_a_layer());
  ASSERT_FALSE(stream.stats().complete);
  for (std::uint32_t i = 0; i < stream.object_count(); ++i) {
    const gl::GpuObject* g = stream.object(i);
    ASSERT_NE(g, nullptr);
    const int level = g->resident_lod(0);
    EXPECT_GT(level, 0);
    for (int p = 0; p < 3; ++p) EXPECT_LE(lod_coefficients(g->layers(p), level), g->resident_layers(p));
  }
  stream.finish();
  stats = stream.stats();
  EXPECT_TRUE(stats.complete);
  for (const gl::ObjectStreamStats& o : stats.objects) {
    EXPECT_EQ(o.resident_layers, o.layers) << o.name;
    EXPECT_EQ(o.resident, o.wanted) << o.name;
    EXPECT_EQ(o.in_flight, 0u) << o.name;
  }
}

// Budgeted streaming copies through the persistently mapped staging ring, and what it uploads
// is exactly what a direct upload gives: the frame drawn after streaming completes equals the
// frame drawn from an asset uploaded all at once, bit for bit.
TEST_F(SceneRenderTest, StagedUploadsDrawWhatDirectUploadsDraw) {
  SLF_REQUIRE_GL();
  auto cs = load_cooked_scene(cook(Method::ceob));
  ASSERT_TRUE(cs) << cs.error();
  auto renderer = SceneRenderer::create(cs.value());
  ASSERT_TRUE(renderer);
  auto target = RenderTarget::create(64, 48);
  ASSERT_TRUE(target);
  gl::MaterialLibrary materials;
  gl::AssetStreamer direct(cs.value().slf);
  direct.finish();
  ASSERT_TRUE(renderer.value().draw(target.value(), test_camera(), direct, materials, nearest()));
  const cook::RgbImage expected = target.value().read();

  gl::AssetStreamer staged(cs.value().slf, {.frame_budget = 4096});
  for (int frame = 0; frame < 5000 && !staged.stats().complete; ++frame) {
    if (!staged.stats().loading_done) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    staged.update();
  }
  const gl::StreamStats stats = staged.stats();
  ASSERT_TRUE(stats.complete);
  EXPECT_TRUE(stats.staging_error.empty()) << stats.staging_error;
  std::uint64_t layer_bytes = 0; // every coefficient layer went through the ring
  for (std::uint32_t i = 0; i < staged.object_count(); ++i) layer_bytes += staged.object(i)->memory().coefficients;
  EXPECT_EQ(stats.staged, layer_bytes);
  ASSERT_TRUE(renderer.value().draw(target.value(), test_camera(), staged, materials, nearest()));
  EXPECT_EQ(target.value().read().pixels, expected.pixels);
}

// A corrupt or missing asset: the streamer says why, no object is on the GPU, and the scene
// still draws (every object with its glTF material).
TEST_F(SceneRenderTest, ACorruptAssetFallsBackWithoutACrash) {
  SLF_REQUIRE_GL();
  auto cs = load_cooked_scene(cook(Method::ceob));
  ASSERT_TRUE(cs) << cs.error();
  {
    std::fstream f(cs.value().slf, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.write("garbage!", 8);
  }
  gl::AssetStreamer stream(cs.value().slf);
  stream.finish();
  ASSERT_TRUE(stream.asset_error().has_value());
  EXPECT_NE(stream.asset_error()->find("scene.slf"), std::string::npos) << *stream.asset_error();
  EXPECT_EQ(stream.object(0), nullptr);
  auto renderer = SceneRenderer::create(cs.value());
  ASSERT_TRUE(renderer);
  auto target = RenderTarget::create(32, 24);
  ASSERT_TRUE(target);
  gl::MaterialLibrary materials;
  EXPECT_TRUE(renderer.value().draw(target.value(), test_camera(), stream, materials, {}));
  fs::remove(cs.value().slf);
  gl::AssetStreamer missing(cs.value().slf);
  missing.finish();
  ASSERT_TRUE(missing.asset_error().has_value());
}

} // namespace
} // namespace slf::view
