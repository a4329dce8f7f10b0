// slf-render: a path-traced pinhole view of a glTF scene, the ground truth that decoded
// surface light fields are compared against. A thin shell over slf::cook::render_view.
//
// Exit codes: 0 success, 1 invalid input (the scene), 2 invalid arguments, 3 I/O failure,
// 4 internal error, 130 cancelled. The output is written only when the render completed.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "progress_bar.h"
#include "slf/cook/trace/embree_scene.h"
#include "slf/cook/trace/lights.h"
#include "slf/cook/trace/path_tracer.h"
#include "slf/cook/import/gltf_import.h"
#include "slf/cook/render/render.h"

namespace {

std::atomic<bool> g_cancel{false};
extern "C" void on_sigint(int) { g_cancel = true; }

int fail(int code, const std::string& what) {
  fmt::print(stderr, "slf-render: error: {}\n", what);
  return code;
}

bool parse_vec3(const std::string& text, glm::vec3& out) {
  float x, y, z;
  char tail;
  if (std::sscanf(text.c_str(), "%f,%f,%f%c", &x, &y, &z, &tail) != 3) return false;
  out = {x, y, z};
  return true;
}

} // namespace

int main(int argc, char** argv) {
  using namespace slf::cook;
  CLI::App app{"slf-render: path-traced reference view of a glTF scene (EXR/PFM linear radiance, PNG tone-mapped)"};
  std::string scene_path, output, size = "512x512", look_from, look_at;
  int camera = -1, spp = 64, threads = 0;
  float fov = 45.0f, exposure = 0.0f;
  std::uint64_t seed = 1;
  bool quiet = false;
  app.add_option("scene", scene_path, "Scene (.gltf or .glb)")->required();
  app.add_option("-o,--output", output, "Output image: .exr, .pfm (linear radiance) or .png (sRGB, clamped)")->required();
  app.add_option("--camera", camera, "Use the scene's glTF camera N")->check(CLI::NonNegativeNumber);
  app.add_option("--look-from", look_from, "Camera position x,y,z");
  app.add_option("--look-at", look_at, "Camera target x,y,z");
  app.add_option("--fov", fov, "Vertical field of view in degrees (with --look-from)")->check(CLI::Range(0.1f, 179.0f));
  app.add_option("--size", size, "Image size WxH");
  app.add_option("--spp", spp, "Paths per pixel")->check(CLI::Range(1, 1 << 20));
  app.add_option("--exposure", exposure, "PNG only: scale by 2^EV before clamping");
  app.add_option("--seed", seed, "Random seed");
  app.add_option("--threads", threads, "Worker threads (0: all cores); the image does not depend on it")->check(CLI::Range(0, 1024));
  app.add_flag("--quiet", quiet, "No progress output");

  RenderParams params;
  PinholeCamera view;
  bool explicit_view = false;
  try {
    app.parse(argc, argv);
    if (std::sscanf(size.c_str(), "%dx%d", &params.width, &params.height) != 2 || params.width < 1 || params.height < 1 ||
        params.width > 16384 || params.height > 16384)
      throw CLI::ValidationError("--size", fmt::format("'{}' is not WxH with 1..16384 per side", size));
    if (look_from.empty() != look_at.empty()) throw CLI::ValidationError("--look-from and --look-at go together");
    if (!look_from.empty()) {
      if (camera >= 0) throw CLI::ValidationError("give either --camera or --look-from/--look-at, not both");
      if (!parse_vec3(look_from, view.position)) throw CLI::ValidationError("--look-from", "'" + look_from + "' is not x,y,z");
      if (!parse_vec3(look_at, view.look_at)) throw CLI::ValidationError("--look-at", "'" + look_at + "' is not x,y,z");
      view.vertical_fov = fov * 3.14159265f / 180.0f;
      explicit_view = true;
    }
    image_format_for(output);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const std::invalid_argument& e) {
    return fail(2, e.what());
  }
  params.spp = spp;
  params.seed = seed;
  params.threads = threads;

  Scene scene;
  try {
    scene = import_gltf(scene_path);
  } catch (const ImportError& e) {
    return fail(1, e.what());
  }
  try {
    const EmbreeScene geometry(scene);
    const Lights lights(geometry);
    const PathTracer tracer(geometry, lights);
    if (!explicit_view) {
      try {
        if (camera >= 0) view = camera_from_scene(scene, camera);
        else if (!scene.cameras.empty() && !scene.cameras.front().orthographic) view = camera_from_scene(scene, 0);
        else view = framing_camera(geometry.bounds_lo(), geometry.bounds_hi());
      } catch (const std::invalid_argument& e) {
        return fail(2, fmt::format("--camera: {}", e.what()));
      }
    }
    std::signal(SIGINT, on_sigint);
    const bool tty = isatty(fileno(stderr)) != 0;
    const auto start = std::chrono::steady_clock::now();
    int last_percent = -1;
    const RgbImage image = render_view(tracer, view, params, [&](int done, int total) {
      if (!quiet) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const int percent = 100 * done / total;
        if (tty || percent / 10 != last_percent / 10 || done == total) {
          const double eta = elapsed / done * (total - done);
          fmt::print(stderr, "{}render: {}/{} rows ({}%), {:.0f} s elapsed, ETA {:.0f} s{}", tty ? "\r\033[K" : "", done,
                     total, percent, elapsed, eta, tty && done < total ? "" : "\n");
        }
        last_percent = percent;
      }
      return !g_cancel.load();
    });
    write_image(output, image, image_format_for(output), exposure);
    if (!quiet) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      fmt::print(stderr, "wrote {} ({}x{}, {} spp, {:.1f} s)\n", output, params.width, params.height, params.spp, elapsed);
    }
    return 0;
  } catch (const RenderCancelled&) {
    return fail(130, "cancelled; no output written");
  } catch (const std::invalid_argument& e) {
    return fail(1, fmt::format("{}: {}", scene_path, e.what()));
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    return fail(what.rfind(output, 0) == 0 ? 3 : 1, what);
  } catch (const std::exception& e) {
    return fail(4, fmt::format("internal error: {}", e.what()));
  }
}
