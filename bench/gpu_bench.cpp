// SPDX-License-Identifier: Apache-2.0
// slf-gpu-bench: the GPU runtime measured (docs/runtime.md, "Measured"). For each cooked scene
// and each method whose asset sits beside it, headless through EGL:
//   - streaming: the time from creating the AssetStreamer to the first frame in which every
//     object draws its SLF (coarse levels), and to full residency, at the default 2 MiB per
//     frame, each frame an update, a draw and a glFinish (shaders are built before the clock
//     starts, as an engine builds them at load);
//   - frame time per LOD level (so decode cost against the coefficient count t) and texel mode
//     (nearest, bilinear): the median of --frames draws, wall clock with glFinish, and their
//     GPU timer queries (which llvmpipe under-reports);
//   - with --reference (slf-render's .pfm of the same camera), the image-space PSNR of every
//     such frame, and of frames decoded in normal-only tangent frames (what ignoring the cooked
//     TANGENT costs);
//   - bytes: the asset's planes, the GPU memory, and the bytes one fragment fetches by the
//     layout's model (coefficient words, dictionary texels of the bilinear footprints, info and
//     lookup), averaged over the HRDFs.
// Prints one table (markdown), ratios to CPCA where the scene has it. A benchmark, not a test:
// absolute times drift on a shared machine, ratios in one run are what to compare.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "slf/core/lod.h"
#include "slf/cook/import/camera.h"
#include "slf/cook/render/image_compare.h"
#include "slf/cook/render/image_io.h"
#include "slf/format/slf_reader.h"
#include "slf/gl/headless_context.h"
#include "slf/gl/program.h"
#include "slf/view/scene_renderer.h"

namespace {

using namespace slf;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Bytes one decode of an HRDF at LOD `level` fetches, by the GPU layout (slf_layout.h): the
// info words, per coefficient its packed word and its dictionary texels (a linearly filtered
// fetch reads a 2x2 footprint of fp16 texels: CEOB one for U and one for V, CPCA and K-SVD one
// for the atom, SH none: its basis is evaluated), CPCA's and CEOB's cluster mean (ceob.glsl
// fetches it whether or not the cluster keeps one). Averaged over the asset's HRDFs.
struct FetchModel {
  double texel_decode = 0.0;  // bytes per HRDF decode, texel placement
  double vertex_decode = 0.0; // bytes per HRDF decode, vertex placement
  double texel_share = 1.0;   // the share of HRDFs on texel grids
};

FetchModel fetch_model(const SlfAsset& asset, int level) {
  constexpr double kFootprint = 4 * 2.0; // 2x2 fp16 texels
  double texel = 0, vertex = 0, nt = 0, nv = 0;
  for (const SlfObject& o : asset.objects) {
    double bytes = 0.0;
    const std::size_t n = o.planes[0].encoded.n();
    if (n == 0) continue;
    for (const auto& plane : o.planes) {
      const EncodedPlane& e = plane.encoded;
      const std::size_t keep = lod_coefficients(lod_budget(e), level);
      double coefficients = 0.0;
      for (std::size_t i = 0; i < e.n(); ++i) coefficients += static_cast<double>(std::min(e.coefficient_count(i), keep));
      const double per = e.method == Method::ceob ? 4 + 2 * kFootprint : e.method == Method::sh ? 4.0 : 4 + kFootprint;
      const bool mean = e.method == Method::cpca || e.method == Method::ceob;
      bytes += 8.0 + (mean ? kFootprint : 0.0) + per * coefficients / static_cast<double>(e.n());
    }
    if (o.placement.kind == PlacementKind::texel_grid) {
      texel += (bytes + 4.0) * static_cast<double>(n); // + the lookup texel
      nt += static_cast<double>(n);
    } else {
      vertex += bytes * static_cast<double>(n);
      nv += static_cast<double>(n);
    }
  }
  FetchModel m;
  m.texel_decode = nt > 0 ? texel / nt : 0.0;
  m.vertex_decode = nv > 0 ? vertex / nv : 0.0;
  m.texel_share = nt + nv > 0 ? nt / (nt + nv) : 1.0;
  return m;
}

struct Row {
  std::string scene;
  Method method = Method::ceob;
  int lod = 0;
  std::string texel;
  double coefficients = 0; // Y/Cb/Cr per HRDF at this level, summed (the largest counts)
  double frame_ms = 0, timer_ms = 0, psnr = NAN, psnr_normal_frames = NAN, fetch_bytes = 0;
  std::uint64_t asset_bytes = 0, gpu_bytes = 0;
  double first_frame_ms = 0, resident_ms = 0;
  int resident_frames = 0;
  double load_ms = 0, prepare_ms = 0; // the loading thread's work, timed again on this thread
};

struct Options {
  std::vector<std::string> scenes;
  std::string reference, size = "960x540", csv, look_from, look_at;
  int camera = -1, frames = 9, levels = 4, width = 960, height = 540, supersample = 4;
  float fov = 45.0f;
  bool all_methods = true;
};

cook::PinholeCamera bench_camera(const Options& o, const view::CookedScene& s, const view::SceneRenderer& r) {
  std::optional<cook::PinholeCamera> view;
  if (!o.look_from.empty()) {
    const auto from = cook::parse_point(o.look_from), at = cook::parse_point(o.look_at);
    if (!from || !at) throw std::invalid_argument("--look-from and --look-at take x,y,z");
    view.emplace();
    view->position = *from;
    view->look_at = *at;
    view->vertical_fov = o.fov * std::numbers::pi_v<float> / 180.0f;
  }
  return cook::choose_camera(s.scene, view, o.camera >= 0 ? std::optional<int>(o.camera) : std::nullopt, r.bounds_lo(),
                             r.bounds_hi());
}

// The median of `frames` draws: the GPU timer query of the draw, and the wall time of the draw
// and a glFinish. On a GPU the two agree up to the CPU's submission time; llvmpipe's timer sees
// only a few percent of its rasterisation (it runs on worker threads after the query ends), so
// there the wall time is the frame's cost.
struct DrawTime {
  double timer_ms = 0, wall_ms = 0;
};

DrawTime time_draws(view::SceneRenderer& renderer, const view::RenderTarget& target, const cook::PinholeCamera& camera,
                    const gl::AssetStreamer& stream, gl::MaterialLibrary& materials, const view::DrawOptions& draw, int frames) {
  GLuint query = 0;
  glGenQueries(1, &query);
  std::vector<double> timer, wall;
  for (int f = 0; f < frames + 1; ++f) { // the first frame warms caches and is not counted
    glFinish();
    const Clock::time_point start = Clock::now();
    glBeginQuery(GL_TIME_ELAPSED, query);
    if (auto drawn = renderer.draw(target, camera, stream, materials, draw); !drawn) throw std::runtime_error(drawn.error());
    glEndQuery(GL_TIME_ELAPSED);
    glFinish();
    const double ms = ms_since(start);
    GLuint64 ns = 0;
    glGetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
    if (f == 0) continue;
    timer.push_back(static_cast<double>(ns) * 1e-6);
    wall.push_back(ms);
  }
  glDeleteQueries(1, &query);
  std::sort(timer.begin(), timer.end());
  std::sort(wall.begin(), wall.end());
  return {timer[timer.size() / 2], wall[wall.size() / 2]};
}

std::vector<Row> bench_method(const Options& o, const fs::path& gltf, Method method, const cook::RgbImage* reference) {
  auto scene = view::load_cooked_scene(gltf, method);
  if (!scene) throw std::runtime_error(scene.error());
  auto renderer = view::SceneRenderer::create(scene.value());
  if (!renderer) throw std::runtime_error(renderer.error());
  auto target = view::RenderTarget::create(o.width, o.height);
  if (!target) throw std::runtime_error(target.error());
  auto fine = view::RenderTarget::create(o.width * o.supersample, o.height * o.supersample);
  if (!fine) throw std::runtime_error(fine.error());
  const cook::PinholeCamera camera = bench_camera(o, scene.value(), renderer.value());
  gl::MaterialLibrary materials;
  if (auto p = materials.material(method); !p) throw std::runtime_error(p.error());
  if (auto p = materials.material(Method::cpca); !p) throw std::runtime_error(p.error()); // the fallback's
  {
    // One frame with everything resident before the clock starts: drivers finish compiling a
    // program at its first draw (llvmpipe's JIT takes 0.1-0.3 s), which engines do at load.
    gl::AssetStreamer warm(scene.value().slf);
    warm.finish();
    if (auto drawn = renderer.value().draw(target.value(), camera, warm, materials, {}); !drawn) throw std::runtime_error(drawn.error());
    glFinish();
  }

  // Streaming, as an engine's frame loop sees it.
  const Clock::time_point start = Clock::now();
  gl::AssetStreamer stream(scene.value().slf);
  double first_ms = -1.0, resident_ms = -1.0;
  int frames = 0;
  const auto all_drawing = [&] {
    for (std::uint32_t i = 0; i < stream.object_count(); ++i) {
      const gl::GpuObject* g = stream.object(i);
      if (g == nullptr) return false;
      for (int p = 0; p < 3; ++p)
        if (g->layers(p) > 0 && g->resident_layers(p) == 0) return false;
    }
    return stream.stats().loading_done;
  };
  while (resident_ms < 0.0) {
    stream.update();
    if (auto drawn = renderer.value().draw(target.value(), camera, stream, materials, {}); !drawn)
      throw std::runtime_error(drawn.error());
    glFinish();
    ++frames;
    if (first_ms < 0.0 && all_drawing()) first_ms = ms_since(start);
    if (stream.stats().complete) resident_ms = ms_since(start);
    if (stream.asset_error()) throw std::runtime_error(*stream.asset_error());
    if (ms_since(start) > 120e3) throw std::runtime_error("streaming did not complete in 120 s");
  }

  // The image a path tracer's pixel integrates: N x N samples per pixel, box-filtered.
  const auto pixel_integral = [&](const view::DrawOptions& draw) {
    if (auto drawn = renderer.value().draw(fine.value(), camera, stream, materials, draw); !drawn)
      throw std::runtime_error(drawn.error());
    return cook::box_filter(fine.value().read(), o.supersample);
  };

  // What the loading thread spent, timed again here: open + load_object (checksums, zstd,
  // validation, the EncodedPlanes) and prepare_object (the GPU layout).
  double load_ms = 0.0, prepare_ms = 0.0;
  {
    Clock::time_point t = Clock::now();
    auto file = SlfFile::open(scene.value().slf);
    if (!file) throw std::runtime_error(file.error().message());
    load_ms += ms_since(t);
    for (std::uint32_t i = 0; i < file.value().header().object_count; ++i) {
      t = Clock::now();
      auto object = load_object(file.value(), i);
      if (!object) throw std::runtime_error(object.error().message());
      load_ms += ms_since(t);
      t = Clock::now();
      if (auto prepared = gl::prepare_object(object.value()); !prepared) throw std::runtime_error(prepared.error());
      prepare_ms += ms_since(t);
    }
  }

  const auto asset = load_asset(scene.value().slf);
  if (!asset) throw std::runtime_error(asset.error().message());
  std::uint64_t asset_bytes = 0, gpu_bytes = 0;
  for (std::uint32_t i = 0; i < stream.object_count(); ++i)
    if (const gl::GpuObject* g = stream.object(i)) {
      asset_bytes += g->asset_bytes();
      gpu_bytes += g->memory().total;
    }
  std::uint32_t budget[3] = {0, 0, 0};
  for (const SlfObject& ob : asset.value().objects)
    for (int p = 0; p < 3; ++p) budget[p] = std::max(budget[p], lod_budget(ob.planes[p].encoded));

  std::vector<Row> rows;
  for (int lod = 0; lod < o.levels; ++lod)
    for (int texel : {SLF_TEXEL_NEAREST, SLF_TEXEL_BILINEAR}) {
      view::DrawOptions draw;
      draw.lod_level = lod;
      draw.texel_mode = texel;
      Row r;
      // The scene's name without the method suffix slf-cook adds (cornell_metals.ceob.gltf):
      // rows of one scene cooked in several runs compare with each other.
      const std::string file = gltf.filename().string();
      r.scene = file.substr(0, file.find('.'));
      r.method = method;
      r.lod = lod;
      r.texel = texel == SLF_TEXEL_BILINEAR ? "bilinear" : "nearest";
      for (int p = 0; p < 3; ++p) r.coefficients += lod_coefficients(budget[p], lod);
      const DrawTime t = time_draws(renderer.value(), target.value(), camera, stream, materials, draw, o.frames);
      r.frame_ms = t.wall_ms;
      r.timer_ms = t.timer_ms;
      if (reference) {
        r.psnr = cook::image_psnr(pixel_integral(draw), *reference);
        if (lod == 0) {
          view::DrawOptions normal = draw;
          normal.ignore_tangents = true;
          r.psnr_normal_frames = cook::image_psnr(pixel_integral(normal), *reference);
        }
      }
      const FetchModel f = fetch_model(asset.value(), lod);
      const double texel_decodes = texel == SLF_TEXEL_BILINEAR ? 4.0 : 1.0;
      r.fetch_bytes = f.texel_share * texel_decodes * f.texel_decode + (1.0 - f.texel_share) * 3.0 * f.vertex_decode;
      r.asset_bytes = asset_bytes;
      r.gpu_bytes = gpu_bytes;
      r.first_frame_ms = first_ms;
      r.resident_ms = resident_ms;
      r.resident_frames = frames;
      r.load_ms = load_ms;
      r.prepare_ms = prepare_ms;
      rows.push_back(r);
    }
  return rows;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"slf-gpu-bench: frame time, image PSNR, bytes and streaming times of cooked scenes on the GPU (headless EGL)"};
  Options o;
  app.add_option("scenes", o.scenes, "Cooked scenes (.gltf/.glb written by slf-cook)")->required();
  app.add_option("--reference", o.reference, "slf-render's .pfm of the same camera and size: adds the image PSNR");
  app.add_option("--size", o.size, "Frame size WxH");
  app.add_option("--camera", o.camera, "The scene's glTF camera N (default: its first, as slf-render)");
  app.add_option("--look-from", o.look_from, "Camera position x,y,z");
  app.add_option("--look-at", o.look_at, "Camera target x,y,z");
  app.add_option("--fov", o.fov, "Vertical field of view in degrees (with --look-from)");
  app.add_option("--frames", o.frames, "Timed frames per configuration (median)")->check(CLI::Range(1, 1000));
  app.add_option("--levels", o.levels, "LOD levels to time, from 0")->check(CLI::Range(1, 8));
  app.add_option("--supersample", o.supersample,
                 "PSNR images: N x N samples per pixel, box-filtered, as the path tracer integrates a pixel")
      ->check(CLI::Range(1, 8));
  app.add_option("--csv", o.csv, "Also write the rows as CSV");
  app.add_flag("!--only-referenced", o.all_methods, "Only the method each cooked scene references, not its siblings");
  CLI11_PARSE(app, argc, argv);
  if (std::sscanf(o.size.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 1 || o.height < 1) {
    fmt::print(stderr, "slf-gpu-bench: error: --size '{}' is not WxH\n", o.size);
    return 2;
  }
  auto context = gl::HeadlessContext::create();
  if (!context) {
    fmt::print(stderr, "slf-gpu-bench: error: no headless OpenGL 4.5 context: {}\n", context.error());
    return 4;
  }
  if (auto check = gl::check_context(); !check) {
    fmt::print(stderr, "slf-gpu-bench: error: {}\n", check.error());
    return 4;
  }
  std::optional<cook::RgbImage> reference;
  try {
    if (!o.reference.empty()) {
      reference = cook::read_pfm(o.reference);
      if (reference->width != o.width || reference->height != o.height)
        throw std::runtime_error(fmt::format("{}: {}x{}, but --size is {}x{}", o.reference, reference->width, reference->height,
                                             o.width, o.height));
    }
    std::vector<Row> rows;
    for (const std::string& s : o.scenes) {
      auto probe = view::load_cooked_scene(s);
      if (!probe) throw std::runtime_error(probe.error());
      const std::vector<Method> methods = o.all_methods ? probe.value().methods : std::vector<Method>{probe.value().method};
      for (Method m : methods) {
        fmt::print(stderr, "slf-gpu-bench: {} {}...\n", s, method_name(m));
        const std::vector<Row> r = bench_method(o, s, m, reference ? &*reference : nullptr);
        rows.insert(rows.end(), r.begin(), r.end());
      }
    }
    fmt::print("device: {}\nframe {}x{}; frame ms: the median of {} draws, each followed by glFinish (wall clock), and the "
               "GPU timer query of the same draws; image PSNR against {} with {}x{} samples per pixel; ratios to CPCA's row "
               "of the same scene, level and texel mode\n\n",
               context.value().description(), o.width, o.height, o.frames, o.reference.empty() ? "-" : o.reference,
               o.supersample, o.supersample);
    const auto num = [](double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("–"); };
    fmt::print("Streaming (2 MiB per frame; every frame an update, a draw and a glFinish)\n\n");
    fmt::print("| scene | method | asset KiB | GPU KiB | load ms | prepare ms | first full-scene frame ms | resident ms (frames) |\n");
    fmt::print("|---|---|---|---|---|---|---|---|\n");
    for (const Row& r : rows)
      if (r.lod == 0 && r.texel == "nearest")
        fmt::print("| {} | {} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} ({}) |\n", r.scene, method_name(r.method),
                   static_cast<double>(r.asset_bytes) / 1024.0, static_cast<double>(r.gpu_bytes) / 1024.0, r.load_ms, r.prepare_ms,
                   r.first_frame_ms, r.resident_ms, r.resident_frames);
    fmt::print("\nDecoding\n\n| scene | method | LOD | texel | coefficients Y+Cb+Cr | frame ms | ÷ CPCA | GPU timer ms | "
               "image PSNR dB | normal-only frames dB | fetched B/fragment |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::ofstream csv;
    if (!o.csv.empty()) {
      csv.open(o.csv);
      csv << "scene,method,lod,texel,coefficients,frame_ms,ratio_to_cpca,timer_ms,psnr_db,psnr_normal_frames_db,fetch_bytes,asset_bytes,"
             "gpu_bytes,load_ms,prepare_ms,first_frame_ms,resident_ms,resident_frames\n";
    }
    for (const Row& r : rows) {
      double ratio = NAN;
      for (const Row& c : rows)
        if (c.method == Method::cpca && c.scene == r.scene && c.lod == r.lod && c.texel == r.texel) ratio = r.frame_ms / c.frame_ms;
      fmt::print("| {} | {} | {} | {} | {:.0f} | {:.1f} | {} | {:.2f} | {} | {} | {:.0f} |\n", r.scene, method_name(r.method), r.lod,
                 r.texel, r.coefficients, r.frame_ms, num(ratio, 2), r.timer_ms, num(r.psnr, 2), num(r.psnr_normal_frames, 2),
                 r.fetch_bytes);
      if (csv)
        csv << fmt::format("{},{},{},{},{:.0f},{:.3f},{:.4f},{:.4f},{:.3f},{:.3f},{:.1f},{},{},{:.1f},{:.1f},{:.1f},{:.1f},{}\n",
                           r.scene, method_name(r.method), r.lod, r.texel, r.coefficients, r.frame_ms, ratio, r.timer_ms, r.psnr,
                           r.psnr_normal_frames,
                           r.fetch_bytes, r.asset_bytes, r.gpu_bytes, r.load_ms, r.prepare_ms, r.first_frame_ms, r.resident_ms,
                           r.resident_frames);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "slf-gpu-bench: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
