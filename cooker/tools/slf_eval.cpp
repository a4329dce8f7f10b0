// SPDX-License-Identifier: Apache-2.0
// slf-eval: the rate-distortion sweep of the paper's Figure 4 (CEOB, CPCA, K-SVD and SH at
// 2..64 coefficients) on the synthetic Figure 4 sphere or on HRDFs from a .npy file.
// A thin shell: argument parsing, progress and exit codes; the work is slf::cook's.
//
// Exit codes: 0 success, 1 invalid input data, 2 invalid arguments, 3 I/O failure,
// 4 internal error, 130 cancelled (Ctrl-C). Outputs are written only when everything succeeded.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "slf/core/version.h"
#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/eval/evaluate.h"
#include "slf/tool/stage_progress.h"
#include "slf/tool/tool.h"

namespace {

using namespace slf;
using namespace slf::cook;
using tools::ExitCode;
constexpr const char* kTool = "slf-eval";

std::vector<Method> parse_methods(const std::vector<std::string>& names) {
  std::vector<Method> out;
  for (const std::string& n : names) {
    const Codec* c = find_codec(n);
    if (!c) throw CLI::ValidationError("--methods", fmt::format("unknown method '{}' ({})", n, method_names()));
    out.push_back(c->method());
  }
  return out;
}

int fail(ExitCode code, const std::string& what) { return tools::fail(kTool, code, what); }

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"slf-eval: compare CEOB, CPCA, K-SVD and SH on surface light field data (the paper's Figure 4)"};
  app.set_version_flag("--version", std::string("slf-eval ") + std::string(slf::kVersion));
  std::string input, csv;
  EvalSettings settings;
  SweepConfig& config = settings.sweep;
  std::vector<std::string> methods;
  for (Method m : all_methods()) methods.emplace_back(method_name(m));
  bool quiet = false, no_fp16 = false;

  app.add_option("--synthetic", settings.synthetic, "Generated dataset: fig4 (the paper's Figure 4 sphere)")
      ->check(CLI::IsMember({"fig4"}));
  app.add_option("--input", input,
                 "HRDFs as .npy: float32/64, n x m1 x m2 (one plane) or n x m1 x m2 x 3 (linear RGB); or a baked object: "
                 "an entry <key>.rawslf of slf-cook's --cache folder")
      ->check(CLI::ExistingFile);
  app.add_option("--peak", settings.peak, "Eq. 5's l for --input: the brightest light's emitted radiance (a .rawslf records the bake's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--csv", csv, "Write roughness,method,coefficients,psnr_eq5,psnr,bytes to this file");
  app.add_option("--clusters", config.clusters, "tau: clusters (K-Means++, L1)")->check(CLI::Range(1, 65535));
  app.add_option("--exemplars", config.exemplars, "k: CEOB exemplar pairs per cluster")->check(CLI::Range(1, 65535));
  app.add_option("--atoms", config.atoms, "K-SVD atoms per cluster")->check(CLI::Range(1, 65535));
  app.add_option("--ksvd-iterations", config.ksvd_iterations,
                 "K-SVD: the most training iterations per cluster (it stops once an iteration gains less than 1e-3 of the error)")
      ->check(CLI::Range(1, 10000));
  app.add_option("--error", config.epsilon,
                 "CEOB epsilon: per-HRDF RMSE <= epsilon * peak with fewer than t coefficients where possible")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--train-fraction", config.train_fraction, "CEOB: fraction of each cluster to train on")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--coefficients", config.coefficients, "Coefficient counts to sweep")->delimiter(',')->check(CLI::Range(1, 4096));
  app.add_option("--methods", methods, "Methods to compare")->delimiter(',');
  app.add_option("--roughness", settings.roughness, "fig4: GGX roughness values")->delimiter(',')->check(CLI::Range(1e-4, 1.0));
  app.add_option("--spatial", settings.fig4.spatial, "fig4: spatial samples per side")->check(CLI::Range(1, 1024));
  app.add_option("--seed", config.seed, "Random seed (same seed, same output)");
  app.add_option("--threads", config.threads, "Worker threads (0: all cores); output does not depend on it")
      ->check(CLI::Range(0, 1024));
  app.add_flag("--object-report", settings.object_report,
               "Also encode all three planes at the paper's per-plane settings (t = 32/16/16), with and without 2x chroma subsampling");
  app.add_flag("--no-fp16", no_fp16, "Measure at float precision instead of the fp16 storage precision");
  app.add_flag("--quiet", quiet, "No progress output");
  try {
    app.parse(argc, argv);
    if (settings.synthetic.empty() == input.empty()) throw CLI::ValidationError("give exactly one of --synthetic and --input");
    if (!input.empty() && !settings.peak && std::filesystem::path(input).extension() != ".rawslf")
      throw CLI::ValidationError("--input needs --peak (Eq. 5's brightest light intensity)");
    config.methods = parse_methods(methods);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return static_cast<int>(rc == 0 ? ExitCode::success : ExitCode::invalid_arguments);
  }
  config.fp16 = !no_fp16;
  settings.input = input;

  tools::install_cancel_handler();
  tools::StageProgress bar(quiet);
  try {
    const EvalResult result = evaluate(settings, [&](const ProgressInfo& p) {
      if (p.stage == "sweep" && p.done == 0) bar.restart(); // one bar per dataset
      bar.update(p.stage, p.item, p.done, p.total);
      return !tools::cancel_requested();
    });
    if (!quiet)
      for (const EvalDataset& d : result.datasets)
        fmt::print(stderr, "{}: {} HRDFs of {}x{}, peak {:g}\n", d.name, d.hrdfs, d.m1, d.m2, d.peak);
    fmt::print("Y plane, tau = {}, CEOB k = {}, K-SVD atoms = {}, {} precision{}", config.clusters, config.exemplars,
               config.atoms, config.fp16 ? "fp16" : "float", format_sweep_table(result.rows));
    fmt::print("{}", result.object_report);
    if (!csv.empty()) {
      try {
        write_sweep_csv(csv, result.rows);
      } catch (const std::runtime_error& e) {
        return fail(ExitCode::io, e.what());
      }
      if (!quiet) fmt::print(stderr, "wrote {}\n", csv);
    }
    return 0;
  } catch (const Cancelled&) {
    return fail(ExitCode::cancelled, "cancelled; no output written");
  } catch (const CookError& e) {
    return fail(static_cast<ExitCode>(e.kind()), e.what());
  } catch (const std::exception& e) {
    return fail(ExitCode::internal, fmt::format("internal error: {}", e.what()));
  }
}
