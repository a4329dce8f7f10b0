// slf-cook: glTF scene in, compressed surface light field asset out. A thin shell over
// slf::cook::cook_scene: argument parsing, progress, the report and exit codes.
//
// Exit codes: 0 success, 1 invalid input, 2 invalid arguments, 3 I/O failure, 4 internal
// error, 130 cancelled. Errors go to stderr as "slf-cook: error: <file>: <where>: <what>".
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "slf/cook/codec_registry.h"
#include "slf/cook/cook.h"
#include "slf/cook/gltf_import.h"

namespace {

std::atomic<bool> g_cancel{false};
extern "C" void on_sigint(int) { g_cancel = true; }

int fail(int code, const std::string& what) {
  fmt::print(stderr, "slf-cook: error: {}\n", what);
  return code;
}

} // namespace

int main(int argc, char** argv) {
  using namespace slf;
  using namespace slf::cook;
  CLI::App app{"slf-cook: bake and compress the surface light fields of a glTF scene into a .slf asset"};
  CookSettings s;
  std::string scene, out, angular = "32x16", report_path;
  std::vector<std::string> methods{"ceob"};
  std::vector<std::uint32_t> sparsity{32, 16, 16};
  std::string cache;
  bool quiet = false;
  app.add_option("scene", scene, "Scene (.gltf or .glb)")->required();
  app.add_option("-o,--output", out, "Output folder (receives <scene>.slf)")->required();
  app.add_option("--method", methods, "ceob, cpca, sh, ksvd; several cook one asset each")->delimiter(',');
  app.add_option("--clusters", s.clusters, "tau: clusters per plane")->check(CLI::Range(1, 65535));
  app.add_option("--exemplars", s.exemplars, "k: CEOB exemplar pairs (K-SVD atoms)")->check(CLI::Range(1, 65535));
  app.add_option("--sparsity", sparsity, "t per plane Y,Cb,Cr")->delimiter(',')->expected(3)->check(CLI::Range(1, 65536));
  app.add_option("--error", s.epsilon, "CEOB epsilon (per-HRDF RMSE <= epsilon * peak)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--angular", angular, "HRDF resolution m1xm2");
  app.add_option("--resolution", s.placement.resolution, "Texels per side of each object's grid")->check(CLI::Range(1, 8192));
  app.add_option("--spp", s.bake.incident_samples, "Incident samples per point (shared-incident bake)")->check(CLI::Range(1, 1 << 20));
  app.add_option("--seed", s.seed, "Random seed (same seed, same output)");
  app.add_option("--threads", s.threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 1024));
  app.add_option("--cache", cache, "RawSlf cache folder: re-cooks with the same bake inputs skip the bake");
  app.add_option("--report", report_path, "Write the report as JSON");
  app.add_flag("--quiet", quiet, "No progress output");
  try {
    app.parse(argc, argv);
    if (std::sscanf(angular.c_str(), "%dx%d", &s.bake.m1, &s.bake.m2) != 2 || s.bake.m1 < 1 || s.bake.m2 < 1 ||
        s.bake.m1 > 256 || s.bake.m2 > 256)
      throw CLI::ValidationError("--angular", fmt::format("'{}' is not m1xm2 with 1..256 each", angular));
    s.methods.clear();
    for (const std::string& m : methods) {
      const Codec* c = find_codec(m);
      if (!c) throw CLI::ValidationError("--method", fmt::format("unknown method '{}' (ceob, cpca, sh, ksvd)", m));
      s.methods.push_back(c->method());
    }
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  s.scene = scene;
  s.output_dir = out;
  s.cache_dir = cache;
  for (int p = 0; p < 3; ++p) s.sparsity[p] = sparsity[static_cast<std::size_t>(p)];
  std::signal(SIGINT, on_sigint);
  const bool tty = isatty(fileno(stderr)) != 0;
  const auto start = std::chrono::steady_clock::now();

  try {
    const CookReport report = cook_scene(s, [&](const std::string& stage, std::size_t done, std::size_t total) {
      if (!quiet && (tty || done == total || done == 0)) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        fmt::print(stderr, "{}{}: {}/{}, {:.1f} s{}", tty ? "\r\033[K" : "", stage, done, total, elapsed,
                   tty && done < total ? "" : "\n");
      }
      return !g_cancel.load();
    });
    for (const std::string& w : report.warnings) fmt::print(stderr, "slf-cook: warning: {}\n", w);
    fmt::print("{:<20} {:>6} {:<6} {:>10} {:>10} {:>10} {:>8} {:>7}\n", "object", "HRDFs", "method", "PSNR Y", "PSNR RGB",
               "bytes", "ratio", "bake");
    for (const CookObjectReport& o : report.objects)
      for (const auto& e : o.encodings) {
        const std::size_t bytes = e.bytes[0] + e.bytes[1] + e.bytes[2];
        fmt::print("{:<20} {:>6} {:<6} {:>10.2f} {:>10.2f} {:>10} {:>7.1f}x {:>6}\n", o.name, o.hrdfs,
                   method_name(e.method), e.planes[0].psnr_eq5, e.rgb.psnr_eq5, bytes,
                   static_cast<double>(e.raw_bytes) / static_cast<double>(std::max<std::size_t>(bytes, 1)),
                   o.cache_hit ? "cached" : fmt::format("{:.1f}s", o.bake_seconds));
      }
    for (const auto& p : report.outputs) fmt::print("wrote {}\n", p.string());
    if (!report_path.empty()) {
      std::ofstream json(report_path, std::ios::trunc);
      json << cook_report_json(report) << "\n";
      if (!json) return fail(3, fmt::format("{}: cannot write the report", report_path));
    }
    return 0;
  } catch (const CookCancelled&) {
    return fail(130, "cancelled; no output written");
  } catch (const BakeCancelled&) {
    return fail(130, "cancelled; no output written");
  } catch (const ImportError& e) {
    return fail(1, e.what());
  } catch (const std::invalid_argument& e) {
    return fail(2, fmt::format("{}: {}", scene, e.what()));
  } catch (const std::runtime_error& e) {
    return fail(3, e.what());
  } catch (const std::exception& e) {
    return fail(4, fmt::format("internal error: {}", e.what()));
  }
}
