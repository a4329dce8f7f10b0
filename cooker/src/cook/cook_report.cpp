// SPDX-License-Identifier: Apache-2.0
// What a cook says about itself: the JSON report (slf-cook --report, docs/cook.md lists the
// fields) and the Make-syntax depfile that build systems read (--depfile).
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "slf/cook/cook/cook.h"
#include "slf/core/version.h"

namespace slf::cook {

namespace fs = std::filesystem;

namespace {

// JSON has no infinity: an exact reconstruction's PSNR is written as the largest double.
double finite_or_max(double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::max(); }

// ordered: the report reads in the order the fields are written.
using report_json = nlohmann::ordered_json;

report_json metrics_json(const PlaneMetrics& m) {
  return {{"psnr_eq5", finite_or_max(m.psnr_eq5)}, {"psnr", finite_or_max(m.psnr)}, {"rmse", m.rmse}};
}

} // namespace

std::string cook_report_json(const CookReport& report) {
  using json = report_json;
  json j;
  j["generator"] = std::string(kGenerator);
  j["seconds"] = {{"import", report.import_seconds}, {"place", report.place_seconds}, {"bake", report.bake_seconds},
                  {"cluster", report.cluster_seconds}, {"encode", report.encode_seconds},
                  {"write", report.write_seconds}, {"total", report.total_seconds}};
  j["work"] = {{"bakes", report.bakes},
               {"clusterings", report.clusterings},
               {"encodes", report.encodes},
               {"raw_on_disk", report.raw_on_disk},
               {"raw_reads", report.raw_reads},
               {"ceob_anneals", report.ceob_anneals},
               {"ceob_anneal_hits", report.ceob_anneal_hits},
               {"ceob_anneal_disk_hits", report.ceob_anneal_disk_hits},
               {"cache_entries", report.cache_entries},
               {"cache_bytes", report.cache_bytes},
               {"cache_pruned_entries", report.cache_pruned_entries},
               {"cache_pruned_bytes", report.cache_pruned_bytes}};
  j["warnings"] = report.warnings;
  j["outputs"] = json::array();
  for (const auto& p : report.outputs) j["outputs"].push_back(p.string());
  j["dependencies"] = json::array();
  for (const auto& p : report.dependencies) j["dependencies"].push_back(p.string());
  j["objects"] = json::array();
  static constexpr const char* names[3] = {"Y", "Cb", "Cr"};
  for (const CookObjectReport& o : report.objects) {
    json jo{{"name", o.name},           {"placement", o.placement},       {"resolution", o.resolution},
            {"hrdfs", o.hrdfs},         {"bake_cache_hit", o.cache_hit},  {"bake_seconds", o.bake_seconds},
            {"cluster_seconds", o.cluster_seconds}};
    if (!o.bake_cache_entry.empty()) jo["bake_cache_entry"] = o.bake_cache_entry.string();
    jo["encodings"] = json::array();
    for (const auto& e : o.encodings) {
      json je{{"method", std::string(method_name(e.method))},
              {"clusters", e.clusters},
              {"sparsity", e.sparsity},
              {"error", e.epsilon},
              {"raw_bytes", e.raw_bytes},
              {"bytes", e.total_bytes()},
              {"ratio", static_cast<double>(e.raw_bytes) / static_cast<double>(std::max<std::size_t>(e.total_bytes(), 1))},
              {"cache_hit", e.cache_hit},
              {"encode_seconds", e.seconds}};
      const std::size_t plane_raw = e.raw_bytes / 3; // fp16, n x m1 x m2 per plane
      for (int p = 0; p < 3; ++p) {
        json jp{{"k", e.k[p]},
                {"k_used", e.k_used[p]},
                {"t", e.sparsity[p]},
                {"mean_t", e.mean_coefficients[p]},
                {"raw_bytes", plane_raw},
                {"bytes", e.bytes[p]},
                {"ratio", static_cast<double>(plane_raw) / static_cast<double>(std::max<std::size_t>(e.bytes[p], 1))}};
        jp.update(metrics_json(e.planes[p]));
        je["planes"][names[p]] = jp;
      }
      je["rgb"] = metrics_json(e.rgb);
      if (e.target) {
        json trials = json::array();
        for (const TargetTrial& t : e.target->trials)
          trials.push_back({{e.method == Method::ceob ? "error" : "t", t.knob}, {"psnr_eq5_rgb", finite_or_max(t.psnr)}, {"bytes", t.bytes}});
        je["target"] = {{"kind", target_key(e.target->asked.kind)},
                        {"value", e.target->asked.value},
                        {"met", e.target->met},
                        {"trials", trials}};
      }
      je["lod"] = json::array();
      for (const LodLevelMetrics& l : e.lod)
        je["lod"].push_back({{"level", l.level},
                             {"coefficients", l.coefficients},
                             {"psnr_eq5_y", finite_or_max(l.planes[0].psnr_eq5)},
                             {"psnr_eq5_rgb", finite_or_max(l.rgb.psnr_eq5)}});
      jo["encodings"].push_back(je);
    }
    j["objects"].push_back(jo);
  }
  return j.dump(2);
}

std::string make_depfile(const fs::path& target, const std::vector<fs::path>& dependencies) {
  // Make's escaping, as GCC writes it: a space becomes "\ ", '$' becomes "$$", '#' "\#".
  const auto escape = [](const std::string& s) {
    std::string out;
    for (const char c : s) {
      if (c == ' ') out += "\\ ";
      else if (c == '$') out += "$$";
      else if (c == '#') out += "\\#";
      else out += c;
    }
    return out;
  };
  std::string out = escape(target.string()) + ":";
  for (const fs::path& d : dependencies) out += " \\\n  " + escape(d.string());
  return out + "\n";
}

} // namespace slf::cook
