// SPDX-License-Identifier: Apache-2.0
// slf-cook: glTF scene in, compressed surface light field asset out. A thin shell over
// slf::cook::cook_scene: arguments and the JSON config, progress, the report, the depfile and
// exit codes (docs/cook.md).
//
// Exit codes: 0 success, 1 invalid input, 2 invalid arguments, 3 I/O failure, 4 internal
// error, 130 cancelled. Errors go to stderr as "slf-cook: error: <file>: <where>: <what>".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "slf/core/version.h"
#include "slf/tool/stage_progress.h"
#include "slf/tool/tool.h"
#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/cook/cook.h"
#include "slf/cook/cook/cook_config.h"
#include "slf/cook/write/staged_file.h"

namespace {

using namespace slf;
using namespace slf::cook;

using tools::ExitCode;
constexpr const char* kTool = "slf-cook";

int fail(ExitCode code, const std::string& what) { return tools::fail(kTool, code, what); }

void print_report(const CookReport& report) {
  // k as stored per plane (Y/Cb/Cr): fewer than requested where the clusters need no more.
  fmt::print("{:<20} {:>6} {:<5} {:>5} {:>11} {:>9} {:>9} {:>10} {:>7} {:>8} {:>8}\n", "object", "HRDFs", "meth", "tau",
             "k Y/Cb/Cr", "PSNR Y", "PSNR RGB", "bytes", "ratio", "bake", "encode");
  bool fewer = false;
  for (const CookObjectReport& o : report.objects) {
    if (o.encodings.empty()) fmt::print("{:<20} {:>6} (no samples: not in the asset)\n", o.name, o.hrdfs);
    for (const auto& e : o.encodings) {
      const bool reduced = e.k_used != e.k && e.method != Method::sh;
      fewer |= reduced;
      fmt::print("{:<20} {:>6} {:<5} {:>5} {:>11} {:>9.2f} {:>9.2f} {:>10} {:>6.1f}x {:>8} {:>8}\n", o.name, o.hrdfs,
                 method_name(e.method), e.clusters,
                 fmt::format("{}{}/{}/{}", reduced ? "*" : "", e.k_used[0], e.k_used[1], e.k_used[2]),
                 e.planes[0].psnr_eq5, e.rgb.psnr_eq5, e.total_bytes(),
                 static_cast<double>(e.raw_bytes) / static_cast<double>(std::max<std::size_t>(e.total_bytes(), 1)),
                 o.cache_hit ? "cached" : fmt::format("{:.1f}s", o.bake_seconds),
                 e.cache_hit ? "cached" : fmt::format("{:.1f}s", e.seconds));
    }
  }
  if (fewer)
    fmt::print("* fewer exemplars/components/atoms than requested: no cluster of the plane needed more "
               "(near-constant or repeated HRDFs)\n");
  // The target mode: what each search chose, in how many trials.
  bool target_header = false;
  for (const CookObjectReport& o : report.objects)
    for (const auto& e : o.encodings) {
      if (!e.target) continue;
      if (!target_header) {
        fmt::print("\ntarget (searched: CEOB epsilon, the other methods t)\n");
        target_header = true;
      }
      const auto& t = *e.target;
      const std::string asked = t.asked.kind == QualityTarget::Kind::psnr ? fmt::format("PSNR >= {} dB", t.asked.value)
                                                                          : fmt::format("<= {} bytes", t.asked.value);
      const std::string chosen = e.method == Method::ceob ? fmt::format("error {:.6g}", e.epsilon)
                                                          : fmt::format("t {}/{}/{}", e.sparsity[0], e.sparsity[1], e.sparsity[2]);
      fmt::print("{:<20} {:<5} {:<20} {:<22} {:>9.2f} dB {:>10} bytes {:>6.1f}x  mean t {:.2f}/{:.2f}/{:.2f}  {} trials{}\n",
                 o.name, method_name(e.method), asked, chosen, e.rgb.psnr_eq5, e.total_bytes(),
                 static_cast<double>(e.raw_bytes) / static_cast<double>(std::max<std::size_t>(e.total_bytes(), 1)),
                 e.mean_coefficients[0], e.mean_coefficients[1], e.mean_coefficients[2], t.trials.size(), t.met ? "" : "  NOT MET");
    }
  // LOD: what a streamer shows after each halving of the coefficients (RGB PSNR, Eq. 5).
  bool header = false;
  for (const CookObjectReport& o : report.objects)
    for (const auto& e : o.encodings) {
      if (e.lod.size() < 2) continue;
      if (!header) {
        fmt::print("\nLOD (coefficients Y/Cb/Cr: PSNR RGB)\n");
        header = true;
      }
      std::string line = fmt::format("{:<20} {:<5}", o.name, method_name(e.method));
      for (const LodLevelMetrics& l : e.lod)
        line += fmt::format("  L{} {}/{}/{}: {:.2f}", l.level, l.coefficients[0], l.coefficients[1], l.coefficients[2],
                            l.rgb.psnr_eq5);
      fmt::print("{}\n", line);
    }
  fmt::print("\nwork: {} bakes, {} clusterings, {} encodings; {:.1f} s (import {:.1f}, bake {:.1f}, cluster {:.1f}, "
             "encode {:.1f}, write {:.1f})\n",
             report.bakes, report.clusterings, report.encodes, report.total_seconds, report.import_seconds,
             report.bake_seconds, report.cluster_seconds, report.encode_seconds, report.write_seconds);
  if (report.cache_entries > 0 || report.cache_pruned_entries > 0)
    fmt::print("cache: {} entries, {:.1f} MiB{}\n", report.cache_entries, static_cast<double>(report.cache_bytes) / (1 << 20),
               report.cache_pruned_entries > 0
                   ? fmt::format(" (the limit removed {} least recently used, {:.1f} MiB)", report.cache_pruned_entries,
                                 static_cast<double>(report.cache_pruned_bytes) / (1 << 20))
                   : std::string());
  for (const auto& p : report.outputs) fmt::print("wrote {}\n", p.string());
}

ExitCode exit_code(CookErrorKind kind) { return static_cast<ExitCode>(kind); } // the same numbers

// The flag that sets a config key: "lod_levels" -> "--lod-levels", "sparsity[1]" -> "--sparsity[1]",
// "memory_budget_mb" -> "--memory-budget" (the flags that take MiB say so in their help).
std::string flag_for(std::string key) {
  if (key.ends_with("_mb")) key.resize(key.size() - 3);
  std::replace(key.begin(), key.end(), '_', '-');
  return "--" + key;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"slf-cook: bake and compress the surface light fields of a glTF scene into a .slf asset"};
  app.set_version_flag("--version", std::string("slf-cook ") + std::string(slf::kVersion));
  std::string scene, out, config, angular, report_path, cache, placement, environment, depfile;
  std::vector<std::string> methods;
  std::vector<std::uint32_t> sparsity;
  std::size_t clusters = 0;
  std::uint32_t exemplars = 0;
  double epsilon = 0.0, train_fraction = 0.5, target_psnr = 0.0;
  std::uint64_t budget = 0;
  int resolution = 0, spp = 0, lod_levels = 0, threads = 0;
  std::uint64_t seed = 0;
  std::size_t memory_budget_mb = 0, cache_limit_mb = 0;
  bool quiet = false, chroma = false, no_gltf = false, no_cluster_means = false, require_target = false;
  app.add_option("scene", scene, "Scene (.gltf or .glb)")->required();
  app.add_option("-o,--output", out, "Output folder: <scene>.slf and <scene>.gltf (or .glb)");
  app.add_option("--config", config, "JSON config (docs/cook.md); flags override it");
  app.add_option("--method", methods, fmt::format("{}; several cook one asset each", method_names()))->delimiter(',');
  // Values are judged by check_cook_values, as the config's are: the same message either way.
  app.add_option("--clusters", clusters, "tau: clusters per plane");
  app.add_option("--exemplars", exemplars, "k: CEOB exemplar pairs, K-SVD atoms");
  app.add_option("--sparsity", sparsity, "t per plane Y,Cb,Cr")->delimiter(',')->expected(3);
  app.add_option("--error", epsilon, "CEOB epsilon (per-HRDF RMSE <= epsilon * peak)");
  auto* target_flag = app.add_option("--target-psnr", target_psnr,
                                     "Target mode: search CEOB's epsilon (the others' t) for an RGB Eq. 5 PSNR of at least DB per object");
  app.add_option("--budget", budget, "Target mode: search epsilon (or t) for at most BYTES per object's encoding")
      ->excludes(target_flag);
  app.add_flag("--require-target", require_target,
               "Target mode: exit 5 when an object misses its target (the closest trial is still written)");
  app.add_option("--train-fraction", train_fraction, "CEOB: fraction of each cluster its exemplars train on, (0, 1]");
  app.add_option("--angular", angular, "HRDF resolution m1xm2 (default 32x16)");
  app.add_option("--resolution", resolution, "Texels per side of each object's grid");
  app.add_option("--spp", spp, "Incident samples per point");
  app.add_option("--lod-levels", lod_levels, "LOD levels measured and advertised (each halves t)");
  app.add_option("--placement", placement, "auto (texels where a UV set allows, else vertices), texel, vertex")
      ->check(CLI::IsMember({"auto", "texel", "vertex"}));
  app.add_flag("--chroma-subsample", chroma, "Encode Cb and Cr at half angular resolution");
  app.add_flag("--no-cluster-means", no_cluster_means,
               "CEOB without cluster means (the paper's codec): never encode a cluster less its mean");
  app.add_option("--environment", environment, "Environment: r,g,b radiance or a lat-long .hdr");
  app.add_option("--seed", seed, "Random seed (same seed, same output)");
  app.add_option("--threads", threads, "Worker threads (0: all cores)");
  app.add_option("--memory-budget", memory_budget_mb,
                 "MiB of baked data kept in memory; objects beyond it stream from disk (default 1024; 0: stream every object)");
  app.add_option("--cache", cache, "Cache folder: unchanged bakes and encodings are loaded, not redone");
  app.add_option("--cache-limit", cache_limit_mb,
                 "MiB the cache folder may hold: least recently used entries beyond it are removed after the cook "
                 "(default 0: no limit)");
  app.add_option("--report", report_path, "Write the report as JSON");
  app.add_option("--depfile", depfile, "Write a Make depfile listing every file the cook read");
  app.add_flag("--no-gltf", no_gltf, "Write only the .slf, not the scene referencing it");
  app.add_flag("--quiet", quiet, "No progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(ExitCode::invalid_arguments, fmt::format("command line: {}\nRun with --help for the options.", e.what()));
  }

  CookSettings s;
  CookCliConfig from_config;
  try {
    if (!config.empty()) load_cook_config(config, s, &from_config);
    // Flags given on the command line override the config.
    const auto given = [&](const char* flag) { return app.count(flag) > 0; };
    if (given("--method")) {
      s.methods.clear();
      for (const std::string& m : methods) {
        const Codec* c = find_codec(m);
        if (!c) throw CookError(CookErrorKind::invalid_arguments, "command line", "--method",
                                fmt::format("unknown method '{}' ({})", m, method_names()));
        s.methods.push_back(c->method());
      }
    }
    if (given("--clusters")) s.clusters = clusters;
    if (given("--exemplars")) s.exemplars = exemplars;
    if (given("--sparsity")) s.sparsity = {sparsity[0], sparsity[1], sparsity[2]};
    if (given("--error")) s.epsilon = epsilon;
    if (given("--train-fraction")) s.train_fraction = train_fraction;
    // A target flag replaces the config's scene-wide target of either kind; an object's own
    // target (the config's "objects" table) still applies to it, and an object's own "error"
    // still opts it out (cook.h).
    if (given("--target-psnr")) s.target = QualityTarget{QualityTarget::Kind::psnr, target_psnr};
    if (given("--budget")) s.target = QualityTarget{QualityTarget::Kind::bytes, static_cast<double>(budget)};
    if (given("--angular")) {
      const auto a = parse_angular(angular);
      if (!a) throw CookError(CookErrorKind::invalid_arguments, "command line", "--angular",
                              fmt::format("'{}' is not m1xm2 with 1..{} each", angular, kMaxAngular));
      s.bake.m1 = a->first;
      s.bake.m2 = a->second;
    }
    if (given("--resolution")) s.placement.resolution = resolution;
    if (given("--spp")) s.bake.incident_samples = spp;
    if (given("--lod-levels")) s.lod_levels = lod_levels;
    if (given("--placement"))
      s.placement.mode = placement == "texel" ? PlacementMode::texel
                         : placement == "vertex" ? PlacementMode::vertex : PlacementMode::automatic;
    if (given("--chroma-subsample")) s.chroma_subsample = chroma;
    if (given("--no-cluster-means")) s.cluster_means = !no_cluster_means;
    if (given("--environment")) {
      ImportOptions::EnvironmentOverride env;
      float r = 0, g = 0, b = 0;
      char tail = 0;
      if (std::sscanf(environment.c_str(), "%f,%f,%f%c", &r, &g, &b, &tail) == 3) {
        if (!(r >= 0 && g >= 0 && b >= 0 && std::isfinite(r + g + b)))
          throw CookError(CookErrorKind::invalid_arguments, "command line", "--environment",
                          fmt::format("'{}': colour components must be finite and >= 0", environment));
        env.color = glm::vec3(r, g, b);
      } else {
        env.hdr_path = environment;
      }
      s.environment = env;
    }
    if (given("--seed")) s.seed = seed;
    if (given("--threads")) s.threads = threads;
    if (given("--memory-budget")) s.memory_budget_mb = memory_budget_mb;
    if (given("--cache")) s.cache_dir = cache;
    if (given("--cache-limit")) s.cache_limit_mb = cache_limit_mb;
    if (given("--no-gltf")) s.write_gltf = false;
    if (given("--quiet")) from_config.quiet = quiet;
    if (given("--report")) from_config.report = report_path;
    if (given("--output")) from_config.output = out;
    if (!from_config.output)
      throw CookError(CookErrorKind::invalid_arguments, "command line", "--output",
                      "no output folder: give -o DIR (or \"output\" in the config)");
    s.scene = scene;
    s.output_dir = *from_config.output;
    // The config's values were judged when it was read; whatever is wrong now came from a flag.
    try {
      check_cook_values(s);
    } catch (const CookError& e) {
      throw CookError(e.kind(), "command line", flag_for(e.where()), e.what_only());
    }
    if (s.cache_limit_mb > 0 && s.cache_dir.empty())
      throw CookError(CookErrorKind::invalid_arguments, given("--cache-limit") ? "command line" : s.config_file.string(),
                      given("--cache-limit") ? "--cache-limit" : "cache_limit_mb",
                      "a cache limit needs a cache folder (--cache, or \"cache\" in the config)");
  } catch (const CookError& e) {
    return fail(exit_code(e.kind()), e.what());
  }

  tools::install_cancel_handler();
  tools::StageProgress bar(from_config.quiet.value_or(false));
  try {
    const CookReport report = cook_scene(s, [&](const ProgressInfo& p) {
      bar.update(p.stage, p.item, p.done, p.total);
      return !tools::cancel_requested();
    });
    for (const std::string& w : report.warnings) tools::warn(kTool, w);
    print_report(report);
    // The report and depfile are written after the assets: a build system that sees the
    // depfile knows the outputs are complete.
    if (from_config.report) {
      const std::string json = cook_report_json(report) + "\n";
      try {
        write_file_atomically(*from_config.report, std::as_bytes(std::span(json)));
      } catch (const std::exception& e) {
        return fail(ExitCode::io, e.what());
      }
    }
    if (!depfile.empty()) {
      const std::filesystem::path target = report.outputs.empty() ? s.output_dir : report.outputs.front();
      const std::string text = make_depfile(target, report.dependencies);
      try {
        write_file_atomically(depfile, std::as_bytes(std::span(text)));
      } catch (const std::exception& e) {
        return fail(ExitCode::io, e.what());
      }
    }
    // A build that must meet its targets fails here, after writing everything: the closest trial
    // is there to look at, and a build system that sees the failure cooks again next time.
    if (require_target) {
      std::vector<std::string> missed;
      for (const CookObjectReport& o : report.objects)
        for (const CookObjectReport::Encoding& e : o.encodings)
          if (e.target && !e.target->met) missed.push_back(fmt::format("'{}' ({})", o.name, method_name(e.method)));
      if (!missed.empty())
        return fail(ExitCode::target_not_met,
                    fmt::format("{}: --require-target: {} of the cook's encodings missed the target: {} (the outputs "
                                "hold the closest trials)",
                                scene, missed.size(), fmt::join(missed, ", ")));
    }
    return 0;
  } catch (const Cancelled&) {
    return fail(ExitCode::cancelled, fmt::format("{}: cancelled; no output written", scene));
  } catch (const CookError& e) {
    return fail(exit_code(e.kind()), e.what());
  } catch (const std::bad_alloc&) {
    return fail(ExitCode::internal, fmt::format("{}: out of memory", scene));
  } catch (const std::exception& e) {
    return fail(ExitCode::internal, fmt::format("{}: internal error: {}", scene, e.what()));
  }
}
