// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/render/render.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "cooker/trace/bake_test_scenes.h"
#include "slf/cook/trace/embree_scene.h"
#include "slf/cook/trace/lights.h"
#include "slf/cook/render/image_io.h"
#include "staged_files.h"

namespace slf::cook {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("slf_render_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

// A Lambert quad of albedo rho facing up (+y) under a constant sky of radiance L: the quad
// sees only sky, so it reflects exactly rho * L (white furnace without the enclosure); rays
// that miss it see L.
Scene furnace_quad(float rho, float sky) {
  Scene s;
  s.materials.push_back(test::lambert_material(glm::vec3(rho)));
  test::add_mesh(s, test::make_quad({-1, 0, 1}, {2, 0, 0}, {0, 0, -2}, 0), "floor");
  s.environment.kind = Environment::Kind::constant;
  s.environment.color = glm::vec3(sky);
  return s;
}

TEST(Render, FurnaceQuadIsAlbedoTimesSkyAndMissesSeeTheSky) {
  const Scene scene = furnace_quad(0.6f, 2.0f);
  const EmbreeScene geometry(scene);
  const Lights lights(geometry);
  const PathTracer tracer(geometry, lights);
  PinholeCamera cam;
  cam.position = {0, 3, 0.001f};
  cam.look_at = {0, 0, 0};
  cam.up = {0, 0, -1};
  cam.vertical_fov = 1.2f;
  const RgbImage img = render_view(tracer, cam, {.width = 24, .height = 24, .spp = 64});
  // Centre pixels look at the quad; corners look past it (the quad spans +-1 at distance 3,
  // the view +-tan(0.6) * 3 = +-2.05).
  const glm::vec3 centre = img.at(12, 12);
  const glm::vec3 corner = img.at(0, 0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(centre[c], 0.6f * 2.0f, 0.06f) << "channel " << c;
    EXPECT_NEAR(corner[c], 2.0f, 1e-5f) << "channel " << c;
  }
}

TEST(Render, DeterministicForAnyThreadCountAndSeedDependent) {
  const Scene scene = furnace_quad(0.5f, 1.0f);
  const EmbreeScene geometry(scene);
  const Lights lights(geometry);
  const PathTracer tracer(geometry, lights);
  const PinholeCamera cam = framing_camera(geometry.bounds_lo(), geometry.bounds_hi());
  const RgbImage a = render_view(tracer, cam, {.width = 16, .height = 12, .spp = 4, .seed = 3, .threads = 1});
  const RgbImage b = render_view(tracer, cam, {.width = 16, .height = 12, .spp = 4, .seed = 3, .threads = 2});
  const RgbImage c = render_view(tracer, cam, {.width = 16, .height = 12, .spp = 4, .seed = 4, .threads = 2});
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, c.pixels);
}

TEST(Render, RejectsBadParametersAndCancels) {
  const Scene scene = furnace_quad(0.5f, 1.0f);
  const EmbreeScene geometry(scene);
  const Lights lights(geometry);
  const PathTracer tracer(geometry, lights);
  PinholeCamera cam;
  EXPECT_THROW(render_view(tracer, cam, {.width = 0}), std::invalid_argument);
  EXPECT_THROW(render_view(tracer, cam, {.width = 4, .height = 4, .spp = 0}), std::invalid_argument);
  PinholeCamera degenerate;
  degenerate.look_at = degenerate.position;
  EXPECT_THROW(render_view(tracer, degenerate, {.width = 4, .height = 4, .spp = 1}), std::invalid_argument);
  int calls = 0;
  EXPECT_THROW(render_view(tracer, cam, {.width = 4, .height = 64, .spp = 1, .threads = 1},
                           [&](const ProgressInfo& p) {
                             EXPECT_EQ(p.stage, "render");
                             EXPECT_EQ(p.total, 64u);
                             return ++calls < 3;
                           }),
               Cancelled);
  EXPECT_LT(calls, 64);
  EXPECT_THROW(camera_from_scene(scene, 0), std::invalid_argument);
}

TEST(ImageIo, PfmRoundTripAndFormatsByExtension) {
  RgbImage img{3, 2, {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {9, 10, 11}, {12, 13, 14}, {15.5f, 16, 1e6f}}};
  const auto pfm = scratch("a.pfm");
  write_image(pfm, img, ImageFormat::pfm);
  const RgbImage back = read_pfm(pfm);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.pixels, img.pixels);
  EXPECT_EQ(image_format_for("x.EXR"), ImageFormat::exr);
  EXPECT_EQ(image_format_for("x.png"), ImageFormat::png);
  EXPECT_THROW(image_format_for("x.jpg"), std::invalid_argument);

  const auto png = scratch("a.png");
  write_image(png, img, ImageFormat::png);
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  const auto exr = scratch("a.exr");
  write_image(exr, img, ImageFormat::exr);
  EXPECT_GT(std::filesystem::file_size(exr), 0u);
}

TEST(ImageIo, FailedWriteLeavesExistingFileAndNoTemporary) {
  const auto path = scratch("keep.pfm");
  RgbImage img{1, 1, {{1, 2, 3}}};
  write_image(path, img, ImageFormat::pfm);
  const auto before = std::filesystem::file_size(path);
  RgbImage bad{2, 2, {{1, 2, 3}}}; // wrong pixel count
  EXPECT_THROW(write_image(path, bad, ImageFormat::pfm), std::runtime_error);
  EXPECT_EQ(std::filesystem::file_size(path), before);
  EXPECT_THROW(write_image(scratch("missing") / "dir" / "x.pfm", img, ImageFormat::pfm), std::runtime_error);
  EXPECT_FALSE(slf::testing::holds_staged_temporaries(path.parent_path()));
}

TEST(ImageIo, ReadPfmRejectsTruncatedAndMalformedFiles) {
  const auto path = scratch("t.pfm");
  {
    std::ofstream out(path, std::ios::binary);
    out << "PF\n2 2\n-1.0\n" << std::string(20, '\0');
  }
  EXPECT_THROW(read_pfm(path), std::runtime_error);
  {
    std::ofstream out(path, std::ios::binary);
    out << "P6\n2 2\n255\n";
  }
  EXPECT_THROW(read_pfm(path), std::runtime_error);
  {
    std::ofstream out(path, std::ios::binary);
    out << "PF\n99999999 2\n-1.0\n";
  }
  EXPECT_THROW(read_pfm(path), std::runtime_error);
}

} // namespace
} // namespace slf::cook
