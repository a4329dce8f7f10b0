// SPDX-License-Identifier: Apache-2.0
// slf-render: a path-traced pinhole view of a glTF scene, the ground truth that decoded
// surface light fields are compared against. A thin shell over slf::cook::render_scene:
// arguments, progress and exit codes (slf/tool/tool.h).
//
// Exit codes: 0 success, 1 invalid input (the scene), 2 invalid arguments, 3 I/O failure,
// 4 internal error, 130 cancelled. The output is written only when the render completed.
#include <cstdio>
#include <numbers>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "slf/core/version.h"
#include "slf/cook/render/render_scene.h"
#include "slf/tool/stage_progress.h"
#include "slf/tool/tool.h"

namespace {

using slf::tools::ExitCode;
constexpr const char* kTool = "slf-render";

} // namespace

int main(int argc, char** argv) {
  using namespace slf::cook;
  CLI::App app{"slf-render: path-traced reference view of a glTF scene (EXR/PFM linear radiance, PNG tone-mapped)"};
  app.set_version_flag("--version", std::string("slf-render ") + std::string(slf::kVersion));
  std::string scene_path, output, size = "512x512", look_from, look_at;
  int camera = -1;
  float fov = 45.0f, exposure = 0.0f;
  bool quiet = false;
  RenderSettings settings;
  app.add_option("scene", scene_path, "Scene (.gltf or .glb)")->required();
  app.add_option("-o,--output", output, "Output image: .exr, .pfm (linear radiance) or .png (sRGB, clamped)")->required();
  app.add_option("--camera", camera, "Use the scene's glTF camera N")->check(CLI::NonNegativeNumber);
  app.add_option("--look-from", look_from, "Camera position x,y,z");
  app.add_option("--look-at", look_at, "Camera target x,y,z");
  app.add_option("--fov", fov, "Vertical field of view in degrees (with --look-from)")->check(CLI::Range(0.1f, 179.0f));
  app.add_option("--size", size, "Image size WxH");
  app.add_option("--spp", settings.params.spp, "Paths per pixel")->check(CLI::Range(1, 1 << 20));
  app.add_option("--exposure", exposure, "PNG only: scale by 2^EV before clamping");
  app.add_option("--seed", settings.params.seed, "Random seed");
  app.add_option("--threads", settings.params.threads, "Worker threads (0: all cores); the image does not depend on it")
      ->check(CLI::Range(0, 1024));
  app.add_flag("--quiet", quiet, "No progress output");

  ImageFormat format{};
  try {
    app.parse(argc, argv);
    RenderParams& p = settings.params;
    if (std::sscanf(size.c_str(), "%dx%d", &p.width, &p.height) != 2 || p.width < 1 || p.height < 1 || p.width > 16384 ||
        p.height > 16384)
      throw CLI::ValidationError("--size", fmt::format("'{}' is not WxH with 1..16384 per side", size));
    if (look_from.empty() != look_at.empty()) throw CLI::ValidationError("--look-from and --look-at go together");
    if (!look_from.empty()) {
      if (camera >= 0) throw CLI::ValidationError("give either --camera or --look-from/--look-at, not both");
      PinholeCamera view;
      const auto from = parse_point(look_from), at = parse_point(look_at);
      if (!from) throw CLI::ValidationError("--look-from", "'" + look_from + "' is not x,y,z");
      if (!at) throw CLI::ValidationError("--look-at", "'" + look_at + "' is not x,y,z");
      view.position = *from;
      view.look_at = *at;
      view.vertical_fov = fov * std::numbers::pi_v<float> / 180.0f;
      settings.view = view;
    }
    if (camera >= 0) settings.camera = camera;
    format = image_format_for(output);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return static_cast<int>(rc == 0 ? ExitCode::success : ExitCode::invalid_arguments);
  } catch (const std::invalid_argument& e) {
    return slf::tools::fail(kTool, ExitCode::invalid_arguments, e.what());
  }
  settings.scene = scene_path;

  slf::tools::install_cancel_handler();
  slf::tools::StageProgress bar(quiet);
  try {
    const RenderedScene r = render_scene(settings, [&](const ProgressInfo& p) {
      bar.update(p.stage, p.item, p.done, p.total);
      return !slf::tools::cancel_requested();
    });
    try {
      write_image(output, r.image, format, exposure);
    } catch (const std::runtime_error& e) {
      return slf::tools::fail(kTool, ExitCode::io, e.what());
    }
    if (!quiet)
      fmt::print(stderr, "wrote {} ({}x{}, {} spp, {:.1f} s)\n", output, settings.params.width, settings.params.height,
                 settings.params.spp, r.seconds);
    return 0;
  } catch (const Cancelled&) {
    return slf::tools::fail(kTool, ExitCode::cancelled, "cancelled; no output written");
  } catch (const CookError& e) {
    return slf::tools::fail(kTool, static_cast<ExitCode>(e.kind()), e.what());
  } catch (const std::exception& e) {
    return slf::tools::fail(kTool, ExitCode::internal, fmt::format("internal error: {}", e.what()));
  }
}
