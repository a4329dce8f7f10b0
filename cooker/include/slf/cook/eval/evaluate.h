// SPDX-License-Identifier: Apache-2.0
// The codec evaluation end to end: the library function behind `slf-eval` (STYLE.md 1). It
// assembles the datasets (the synthetic Figure 4 sphere at each roughness, or HRDFs from a
// .npy file), runs the rate-distortion sweep on each dataset's Y plane, and optionally encodes
// whole objects at the paper's per-plane settings.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "slf/cook/common/cook_error.h"
#include "slf/cook/common/progress.h"
#include "slf/cook/eval/evaluation.h"
#include "slf/cook/eval/synthetic_fig4.h"

namespace slf::cook {

struct EvalSettings {
  // Exactly one source: `synthetic` ("fig4": the sphere at every value of `roughness`, with
  // `fig4`'s other parameters) or `input`: a .npy file with its `peak` (Eq. 5's l), or a baked
  // object, an entry `<key>.rawslf` of slf-cook's cache, whose peak is the bake's unless given.
  std::string synthetic;
  std::vector<double> roughness{0.5, 0.05, 0.005};
  Fig4Params fig4;
  std::filesystem::path input;
  std::optional<double> peak;
  SweepConfig sweep;
  // Also encode every dataset's three planes at t = 32/16/16 with every method, with and
  // without 2x chroma subsampling (format_object_report).
  bool object_report = false;
};

struct EvalDataset {
  std::string name;
  double roughness = -1.0; // < 0: not synthetic
  std::size_t hrdfs = 0;
  int m1 = 0, m2 = 0;
  double peak = 0.0;
};

struct EvalResult {
  std::vector<EvalDataset> datasets;
  std::vector<SweepRow> rows;       // every dataset's sweep, in order
  std::string object_report;        // format_object_report of each encoding, when asked for
};

// Runs the evaluation. Progress: "generate" (datasets), "sweep" (rows; restarted per
// dataset), "object report" (encodings). Throws CookError (invalid_arguments for settings
// that do not fit, naming them; invalid_input naming a bad .npy file) or Cancelled.
EvalResult evaluate(const EvalSettings& settings, const Progress& progress = {});

} // namespace slf::cook
