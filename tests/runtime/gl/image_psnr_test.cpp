// SPDX-License-Identifier: Apache-2.0
// The image-space PSNR of the SLF render against slf-render's path-traced reference of the same
// camera, per method and texel mode, and with normal-only frames, pinned by a checked-in table
// (tests/data/image_psnr_table.csv) within +-0.3 dB: a change to the bake, a codec, the GPU
// decode or the renderer that moves what a user sees shows up as a failing row, with the old
// and new numbers. The content scene's measured table is docs/runtime.md's (scripts/gpu-bench);
// this one is the small test scene, small enough for every CI run.
//
// scripts/pin-image-psnr regenerates the table after an intended change (SLF_WRITE_IMAGE_PSNR_TABLE).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cooked_test_scene.h"
#include "gl_test_util.h"
#include "slf/cook/render/image_compare.h"
#include "slf/cook/render/render_scene.h"
#include "slf/cook/write/staged_file.h"
#include "slf/cook/encode/codec_registry.h"
#include "slf/view/scene_renderer.h"

namespace slf::view {
namespace {

using testing::SceneRenderTest;

constexpr double kTolerance = 0.3; // dB
constexpr int kWidth = 96, kHeight = 72, kSupersample = 3;

std::filesystem::path table_path() { return std::filesystem::path(SLF_IMAGE_PSNR_TABLE); }

std::map<std::string, double> read_table() {
  std::map<std::string, double> out;
  std::ifstream in(table_path());
  std::string line;
  std::getline(in, line); // header
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.rfind(',');
    out[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
  }
  return out;
}

// Over the glossy floor, seeing the light's highlight on it (the light itself out of view).
cook::PinholeCamera camera() {
  cook::PinholeCamera c;
  c.position = {0.0f, 1.0f, -1.4f};
  c.look_at = {0.1f, 0.0f, 0.0f};
  c.vertical_fov = 0.9f;
  return c;
}

TEST_F(SceneRenderTest, ImagePsnrAgainstThePathTracedReferenceMatchesTheTable) {
  SLF_REQUIRE_GL();
  cook::RenderSettings rs;
  // No box (vertex placement on 8 vertices would dominate the error) and a glossier floor, so
  // that the light's highlight is what the frames must get right.
  constexpr testing::CookQuality kQuality{.fine = true, .with_box = false, .floor_roughness = 0.12};
  rs.scene = testing::write_scene(dir_ / "ref", kQuality.with_box, kQuality.floor_roughness);
  rs.view = camera();
  rs.params.width = kWidth;
  rs.params.height = kHeight;
  rs.params.spp = 256;
  rs.params.threads = 2;
  const cook::RgbImage reference = cook::render_scene(rs).image;

  std::map<std::string, double> measured; // "method,texel,frames" -> dB
  for (Method method : cook::all_methods()) {
    auto cs = load_cooked_scene(cook(method, kQuality));
    ASSERT_TRUE(cs) << cs.error();
    auto renderer = SceneRenderer::create(cs.value());
    ASSERT_TRUE(renderer) << renderer.error();
    gl::AssetStreamer stream(cs.value().slf);
    stream.finish();
    auto target = RenderTarget::create(kWidth * kSupersample, kHeight * kSupersample);
    ASSERT_TRUE(target);
    gl::MaterialLibrary materials;
    for (const auto& [texel, name] : {std::pair{SLF_TEXEL_NEAREST, "nearest"}, {SLF_TEXEL_BILINEAR, "bilinear"}})
      for (bool normal_only : {false, true}) {
        DrawOptions draw;
        draw.lod_level = 0;
        draw.texel_mode = texel;
        draw.ignore_tangents = normal_only;
        ASSERT_TRUE(renderer.value().draw(target.value(), camera(), stream, materials, draw));
        const cook::RgbImage image = cook::box_filter(target.value().read(), kSupersample);
        measured[fmt::format("{},{},{}", method_name(method), name, normal_only ? "normal-only" : "stored")] =
            cook::image_psnr(image, reference);
      }
  }

  if (const char* write = std::getenv("SLF_WRITE_IMAGE_PSNR_TABLE"); write && *write) {
    std::string csv = "method,texel,frames,psnr_db\n";
    for (const auto& [key, psnr] : measured) csv += fmt::format("{},{:.2f}\n", key, psnr);
    cook::write_file_atomically(table_path(), std::as_bytes(std::span(csv)));
    GTEST_SUCCEED() << "wrote " << table_path();
    return;
  }
  const std::map<std::string, double> table = read_table();
  ASSERT_FALSE(table.empty()) << table_path() << " is missing or empty (scripts/pin-image-psnr writes it)";
  EXPECT_EQ(table.size(), measured.size()) << "the table and the measurement have different rows";
  for (const auto& [key, psnr] : measured) {
    const auto it = table.find(key);
    if (it == table.end()) {
      ADD_FAILURE() << "no pinned row for " << key;
      continue;
    }
    EXPECT_NEAR(psnr, it->second, kTolerance) << key << " (image PSNR, dB)";
  }
  // What the table must keep showing: decoding in the bake's frames puts the highlight where
  // the path tracer has it; normal-only frames move it (by > 1 dB for the dictionary methods; SH
  // at 8/4/4 coefficients is too smooth to show much of it either way).
  for (Method method : cook::all_methods())
    for (const char* texel : {"nearest", "bilinear"})
      EXPECT_GT(measured[fmt::format("{},{},stored", method_name(method), texel)],
                measured[fmt::format("{},{},normal-only", method_name(method), texel)] + (method == Method::sh ? 0.0 : 1.0))
          << method_name(method) << " " << texel;
}

} // namespace
} // namespace slf::view
