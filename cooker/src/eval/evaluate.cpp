// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/eval/evaluate.h"

#include <array>
#include <stdexcept>

#include <fmt/format.h>

#include "slf/cook/bake/raw_slf_cache.h"
#include "slf/cook/encode/encode_object.h"
#include "slf/cook/eval/npy_io.h"

namespace slf::cook {
namespace {

struct Dataset {
  EvalDataset about;
  RawSlf slf;
  int planes = 3;
};

std::vector<Dataset> assemble(const EvalSettings& s, const Progress& progress) {
  if (s.synthetic.empty() == s.input.empty())
    throw CookError(CookErrorKind::invalid_arguments, "settings", "source", "give exactly one of a synthetic dataset and an input file");
  std::vector<Dataset> out;
  if (!s.input.empty() && s.input.extension() == ".rawslf") {
    // A baked object from slf-cook's cache: all three planes, and the peak the bake recorded.
    RawSlfCacheLoad loaded = load_raw_slf_file(s.input);
    if (!loaded.slf) throw CookError(CookErrorKind::invalid_input, "", "", loaded.miss_reason + " (not a valid .rawslf)");
    if (s.peak) {
      if (!(*s.peak > 0.0)) throw CookError(CookErrorKind::invalid_arguments, "settings", "peak", "the peak must be positive");
      loaded.slf->peak = static_cast<float>(*s.peak);
    }
    if (!(loaded.slf->peak > 0.0f))
      throw CookError(CookErrorKind::invalid_input, s.input.string(), "", "the baked object records no positive peak: give --peak");
    Dataset d;
    d.about.name = fmt::format("{} ({})", loaded.slf->name, s.input.filename().string());
    d.slf = std::move(*loaded.slf);
    out.push_back(std::move(d));
  } else if (!s.input.empty()) {
    if (!s.peak || !(*s.peak > 0.0))
      throw CookError(CookErrorKind::invalid_arguments, "settings", "peak", "an input file needs a positive peak (Eq. 5's l)");
    NpyHrdfs loaded;
    try {
      loaded = read_npy_hrdfs(s.input, static_cast<float>(*s.peak));
    } catch (const std::runtime_error& e) { // the reader's messages start with the path
      throw CookError(CookErrorKind::invalid_input, "", "", e.what());
    }
    out.push_back({{s.input.filename().string(), -1.0}, std::move(loaded.slf), loaded.planes});
  } else {
    if (s.synthetic != "fig4")
      throw CookError(CookErrorKind::invalid_arguments, "settings", "synthetic", fmt::format("unknown dataset '{}' (fig4)", s.synthetic));
    Fig4Params fig4 = s.fig4;
    fig4.seed = s.sweep.seed;
    fig4.threads = s.sweep.threads;
    for (std::size_t i = 0; i < s.roughness.size(); ++i) {
      fig4.roughness = s.roughness[i];
      const std::string name = fmt::format("fig4 sphere, GGX alpha {:g}", s.roughness[i]);
      if (progress && !progress({"generate", name, i, s.roughness.size()})) throw Cancelled("generate", i, s.roughness.size());
      try {
        out.push_back({{name, s.roughness[i]}, make_fig4_sphere(fig4), 3});
      } catch (const std::invalid_argument& e) {
        throw CookError(CookErrorKind::invalid_arguments, "settings", "fig4", e.what());
      }
    }
    if (progress && !progress({"generate", "", s.roughness.size(), s.roughness.size()}))
      throw Cancelled("generate", s.roughness.size(), s.roughness.size());
  }
  for (Dataset& d : out) {
    d.about.hrdfs = d.slf.n;
    d.about.m1 = d.slf.m1;
    d.about.m2 = d.slf.m2;
    d.about.peak = d.slf.peak;
  }
  return out;
}

// Every method at the paper's per-plane settings, whole objects, with and without 2x chroma.
std::string object_report(const std::vector<Dataset>& datasets, const SweepConfig& sweep, const Progress& progress) {
  std::string out;
  const std::size_t total = datasets.size() * 2 * sweep.methods.size();
  std::size_t done = 0;
  for (const Dataset& d : datasets) {
    if (d.planes != 3) {
      out += fmt::format("\n{}: one plane only, no object report\n", d.about.name);
      continue;
    }
    for (bool subsample : {false, true}) {
      for (Method m : sweep.methods) {
        if (progress && !progress({"object report", std::string(method_name(m)), done, total}))
          throw Cancelled("object report", done, total);
        ObjectEncodeParams p;
        p.method = m;
        p.clusters = sweep.clusters;
        p.options = {.seed = sweep.seed, .threads = sweep.threads, .round_to_fp16 = sweep.fp16};
        const std::array<std::uint32_t, 3> t{32, 16, 16};
        for (int plane = 0; plane < 3; ++plane) {
          p.planes[plane].codec = sweep_params(m, t[plane], sweep, d.slf.peak);
          p.planes[plane].subsample_2x = subsample && plane > 0;
        }
        out += "\n" + format_object_report(d.about.name + (subsample ? ", chroma 2x" : ""), m, encode_object(d.slf, p),
                                           raw_bytes_fp16(d.slf));
        ++done;
      }
    }
  }
  return out;
}

} // namespace

EvalResult evaluate(const EvalSettings& s, const Progress& progress) {
  const std::vector<Dataset> datasets = assemble(s, progress);
  EvalResult result;
  try {
    for (const Dataset& d : datasets) {
      result.datasets.push_back(d.about);
      const std::vector<SweepRow> rows =
          run_sweep(d.slf.plane(PlaneId::y), d.slf.peak, d.about.name, d.about.roughness, s.sweep, progress);
      result.rows.insert(result.rows.end(), rows.begin(), rows.end());
    }
    if (s.object_report) result.object_report = object_report(datasets, s.sweep, progress);
  } catch (const std::invalid_argument& e) { // the sweep's parameters (run_sweep checks them all first)
    throw CookError(CookErrorKind::invalid_arguments, "settings", "", e.what());
  }
  return result;
}

} // namespace slf::cook
