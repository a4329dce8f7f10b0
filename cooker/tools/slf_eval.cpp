// slf-eval: the rate-distortion sweep of the paper's Figure 4 (CEOB, CPCA, K-SVD and SH at
// 2..64 coefficients) on the synthetic Figure 4 sphere or on HRDFs from a .npy file.
// A thin shell: argument parsing, progress and exit codes; the work is slf::cook's.
//
// Exit codes: 0 success, 1 invalid input data, 2 invalid arguments, 3 I/O failure,
// 4 internal error, 130 cancelled (Ctrl-C). Outputs are written only when everything succeeded.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "progress_bar.h"
#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/encode/encode_object.h"
#include "slf/cook/eval/evaluation.h"
#include "slf/cook/eval/npy_io.h"
#include "slf/cook/eval/synthetic_fig4.h"

namespace {

using namespace slf;
using namespace slf::cook;

std::atomic<bool> g_cancel{false};
extern "C" void on_sigint(int) { g_cancel = true; }

struct Dataset {
  std::string name;
  double roughness = -1.0;
  RawSlf slf;
  int planes = 3;
};

// Progress on stderr (progress_bar.h), with Ctrl-C as the answer to "go on?".
class Progress {
public:
  explicit Progress(bool quiet) : bar_(quiet) {}
  bool update(const std::string& stage, std::size_t done, std::size_t total) {
    bar_.update(stage, "", done, total);
    return !g_cancel;
  }
  void restart() { bar_.restart(); }

private:
  slf::tools::StageProgress bar_;
};

std::vector<Method> parse_methods(const std::vector<std::string>& names) {
  std::vector<Method> out;
  for (const std::string& n : names) {
    const Codec* c = find_codec(n);
    if (!c) throw CLI::ValidationError("--methods", fmt::format("unknown method '{}' ({})", n, method_names()));
    out.push_back(c->method());
  }
  return out;
}

int fail(int code, const std::string& what) {
  fmt::print(stderr, "slf-eval: error: {}\n", what);
  return code;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"slf-eval: compare CEOB, CPCA, K-SVD and SH on surface light field data (the paper's Figure 4)"};
  std::string synthetic, input, csv;
  std::optional<double> peak;
  SweepConfig config;
  std::vector<std::string> methods;
  for (Method m : all_methods()) methods.emplace_back(method_name(m));
  std::vector<double> roughness{0.5, 0.05, 0.005};
  Fig4Params fig4;
  bool object_report = false, quiet = false, no_fp16 = false;

  app.add_option("--synthetic", synthetic, "Generated dataset: fig4 (the paper's Figure 4 sphere)")
      ->check(CLI::IsMember({"fig4"}));
  app.add_option("--input", input, "HRDFs as .npy: float32/64, n x m1 x m2 (one plane) or n x m1 x m2 x 3 (linear RGB)")
      ->check(CLI::ExistingFile);
  app.add_option("--peak", peak, "Eq. 5's l for --input: the brightest light's emitted radiance")
      ->check(CLI::PositiveNumber);
  app.add_option("--csv", csv, "Write roughness,method,coefficients,psnr_eq5,psnr,bytes to this file");
  app.add_option("--clusters", config.clusters, "tau: clusters (K-Means++, L1)")->check(CLI::Range(1, 65535));
  app.add_option("--exemplars", config.exemplars, "k: CEOB exemplar pairs per cluster")->check(CLI::Range(1, 65535));
  app.add_option("--atoms", config.atoms, "K-SVD atoms per cluster")->check(CLI::Range(1, 65535));
  app.add_option("--error", config.epsilon,
                 "CEOB epsilon: per-HRDF RMSE <= epsilon * peak with fewer than t coefficients where possible")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--train-fraction", config.train_fraction, "CEOB: fraction of each cluster to train on")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--coefficients", config.coefficients, "Coefficient counts to sweep")->delimiter(',')->check(CLI::Range(1, 4096));
  app.add_option("--methods", methods, "Methods to compare")->delimiter(',');
  app.add_option("--roughness", roughness, "fig4: GGX roughness values")->delimiter(',')->check(CLI::Range(1e-4, 1.0));
  app.add_option("--spatial", fig4.spatial, "fig4: spatial samples per side")->check(CLI::Range(1, 1024));
  app.add_option("--seed", config.seed, "Random seed (same seed, same output)");
  app.add_option("--threads", config.threads, "Worker threads (0: all cores); output does not depend on it")
      ->check(CLI::Range(0, 1024));
  app.add_flag("--object-report", object_report,
               "Also encode all three planes at the paper's per-plane settings (t = 32/16/16), with and without 2x chroma subsampling");
  app.add_flag("--no-fp16", no_fp16, "Measure at float precision instead of the fp16 storage precision");
  app.add_flag("--quiet", quiet, "No progress output");
  try {
    app.parse(argc, argv);
    if (synthetic.empty() == input.empty()) throw CLI::ValidationError("give exactly one of --synthetic and --input");
    if (!input.empty() && !peak) throw CLI::ValidationError("--input needs --peak (Eq. 5's brightest light intensity)");
    config.methods = parse_methods(methods);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  config.fp16 = !no_fp16;
  fig4.threads = config.threads;
  fig4.seed = config.seed;
  std::signal(SIGINT, on_sigint);
  Progress progress(quiet);

  try {
    std::vector<Dataset> datasets;
    if (!input.empty()) {
      NpyHrdfs loaded = read_npy_hrdfs(input, static_cast<float>(*peak));
      datasets.push_back({std::filesystem::path(input).filename().string(), -1.0, std::move(loaded.slf), loaded.planes});
    } else {
      std::size_t done = 0;
      for (double a : roughness) {
        fig4.roughness = a;
        datasets.push_back({fmt::format("fig4 sphere, GGX alpha {:g}", a), a, make_fig4_sphere(fig4), 3});
        if (!progress.update("generating fig4", ++done, roughness.size())) return fail(130, "cancelled");
      }
    }

    std::vector<SweepRow> rows;
    for (const Dataset& d : datasets) {
      if (!quiet)
        fmt::print(stderr, "{}: {} HRDFs of {}x{}, peak {:g}\n", d.name, d.slf.n, d.slf.m1, d.slf.m2, d.slf.peak);
      progress.restart();
      const auto sweep = run_sweep(d.slf.plane(PlaneId::y), d.slf.peak, d.name, d.roughness, config,
                                   [&](const SweepRow&, std::size_t done, std::size_t total) {
                                     return progress.update("sweep", done, total);
                                   });
      rows.insert(rows.end(), sweep.begin(), sweep.end());
    }
    fmt::print("Y plane, tau = {}, CEOB k = {}, K-SVD atoms = {}, {} precision{}", config.clusters, config.exemplars,
               config.atoms, config.fp16 ? "fp16" : "float", format_sweep_table(rows));

    if (object_report) {
      for (const Dataset& d : datasets) {
        if (d.planes != 3) {
          fmt::print("\n{}: one plane only, no object report\n", d.name);
          continue;
        }
        for (bool subsample : {false, true}) {
          for (Method m : config.methods) {
            if (g_cancel) return fail(130, "cancelled");
            ObjectEncodeParams p;
            p.method = m;
            p.clusters = config.clusters;
            p.options = {.seed = config.seed, .threads = config.threads, .round_to_fp16 = config.fp16};
            const std::array<std::uint32_t, 3> t{32, 16, 16};
            for (int plane = 0; plane < 3; ++plane) {
              p.planes[plane].codec = sweep_params(m, t[plane], config, d.slf.peak);
              p.planes[plane].subsample_2x = subsample && plane > 0;
            }
            fmt::print("\n{}", format_object_report(d.name + (subsample ? ", chroma 2x" : ""), m, encode_object(d.slf, p),
                                                    raw_bytes_fp16(d.slf)));
          }
        }
      }
    }

    if (!csv.empty()) {
      write_sweep_csv(csv, rows);
      if (!quiet) fmt::print(stderr, "wrote {}\n", csv);
    }
    return 0;
  } catch (const Cancelled&) {
    if (!quiet) fmt::print(stderr, "\n");
    return fail(130, "cancelled; no output written");
  } catch (const std::invalid_argument& e) {
    return fail(2, e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    return fail(3, e.what());
  } catch (const std::runtime_error& e) {
    // Input files report as runtime_error with the path first; writing the CSV too.
    const std::string what = e.what();
    return fail(!csv.empty() && what.rfind(csv, 0) == 0 ? 3 : 1, what);
  } catch (const std::exception& e) {
    return fail(4, fmt::format("internal error: {}", e.what()));
  }
}
