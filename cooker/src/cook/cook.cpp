#include "slf/cook/cook.h"

#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "slf/cook/bake/embree_scene.h"
#include "slf/cook/bake/lights.h"
#include "slf/cook/gltf_import.h"
#include "slf/cook/raw_slf_cache.h"
#include "slf/cook/slf_writer.h"

namespace slf::cook {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void check(const CookSettings& s) {
  if (s.methods.empty()) throw std::invalid_argument("--method: no method given");
  if (s.output_dir.empty()) throw std::invalid_argument("--output: no output folder given");
  if (s.clusters == 0) throw std::invalid_argument("--clusters: tau must be at least 1");
}

SlfEncodeParams encode_params(const CookSettings& s, Method method) {
  SlfEncodeParams p;
  p.method = method;
  p.clusters = s.clusters;
  p.options = {.seed = s.seed, .threads = s.threads, .round_to_fp16 = true};
  for (int plane = 0; plane < 3; ++plane) {
    CodecParams& c = p.planes[plane].codec;
    c.t = s.sparsity[plane];
    c.epsilon = method == Method::ceob ? s.epsilon : 0.0;
    // k: CEOB exemplar pairs, CPCA components (= t, coefficients per HRDF), K-SVD atoms.
    c.k = method == Method::cpca ? s.sparsity[plane] : s.exemplars;
  }
  return p;
}

// A RawSlf with fewer HRDFs than tau cannot be clustered into tau groups: the cook clusters
// such small objects into as many clusters as they have HRDFs, with a warning in the report.
std::size_t clusters_for(const CookSettings& s, std::size_t n) { return std::min(s.clusters, n); }

double finite_or_max(double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::max(); }

} // namespace

CookReport cook_scene(const CookSettings& settings, const CookProgress& progress) {
  check(settings);
  const auto start = Clock::now();
  const auto step = [&](const std::string& stage, std::size_t done, std::size_t total) {
    if (progress && !progress(stage, done, total)) throw CookCancelled();
  };
  CookReport report;

  step("import", 0, 1);
  const Scene scene = import_gltf(settings.scene);
  for (const ImportWarning& w : scene.warnings) report.warnings.push_back(w.message);
  report.import_seconds = seconds_since(start);
  step("import", 1, 1);

  step("place", 0, 1);
  PlacementReport placement_report;
  const std::vector<ObjectSamples> objects = place_samples(scene, settings.placement, &placement_report);
  step("place", 1, 1);

  const EmbreeScene geometry(scene);
  const Lights lights(geometry);
  BakeParams bake = settings.bake;
  bake.seed = settings.seed;
  bake.threads = settings.threads;

  std::vector<SlfAsset> assets(settings.methods.size());
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const ObjectSamples& samples = objects[o];
    CookObjectReport object;
    object.name = samples.name;
    object.placement = placement_report.objects[o].reason;
    object.hrdfs = samples.points.size();
    if (samples.points.empty()) {
      report.objects.push_back(object);
      continue;
    }
    const auto bake_start = Clock::now();
    RawSlf raw;
    bool hit = false;
    RawSlfCacheKey key{};
    if (!settings.cache_dir.empty()) {
      key = raw_slf_cache_key(scene, samples, bake);
      RawSlfCacheLoad cached = load_raw_slf(settings.cache_dir, key);
      if (cached.slf) {
        raw = std::move(*cached.slf);
        hit = true;
      }
    }
    if (!hit) {
      const std::string stage = "bake " + samples.name;
      raw = bake_slf(geometry, lights, samples, bake, [&](const BakeProgressInfo& info) {
        return !progress || progress(stage, info.done, info.total);
      });
      if (!settings.cache_dir.empty()) store_raw_slf(settings.cache_dir, key, raw);
    }
    object.cache_hit = hit;
    object.bake_seconds = seconds_since(bake_start);

    Placement where;
    where.kind = samples.kind;
    where.width = static_cast<std::uint32_t>(samples.width);
    where.height = static_cast<std::uint32_t>(samples.height);
    where.uv_set = static_cast<std::uint32_t>(samples.uv_set);
    if (samples.kind == PlacementKind::vertex) where.vertex_count = samples.lookup.size();
    for (std::size_t m = 0; m < settings.methods.size(); ++m) {
      step(fmt::format("encode {} {}", samples.name, method_name(settings.methods[m])), 0, 1);
      SlfEncodeParams params = encode_params(settings, settings.methods[m]);
      params.clusters = clusters_for(settings, raw.n);
      if (params.clusters != settings.clusters && m == 0)
        report.warnings.push_back(fmt::format("object '{}': {} HRDFs, fewer than tau = {}: clustered into {}",
                                              samples.name, raw.n, settings.clusters, params.clusters));
      EncodedSlf encoded;
      try {
        encoded = encode_slf(raw, params);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fmt::format("object '{}': {}", samples.name, e.what()));
      }
      CookObjectReport::Encoding enc;
      enc.method = settings.methods[m];
      enc.planes = encoded.metrics;
      enc.rgb = encoded.rgb;
      enc.bytes = encoded.bytes;
      enc.raw_bytes = raw_bytes_fp16(raw);
      enc.seconds = encoded.seconds;
      object.encodings.push_back(enc);
      assets[m].objects.push_back(make_slf_object(
          samples.name, encoded, params, where,
          {.m1 = static_cast<std::uint32_t>(bake.m1), .m2 = static_cast<std::uint32_t>(bake.m2),
           .spp = static_cast<std::uint32_t>(bake.incident_samples), .seed = bake.seed, .peak = raw.peak}));
      step(fmt::format("encode {} {}", samples.name, method_name(settings.methods[m])), 1, 1);
    }
    report.objects.push_back(std::move(object));
  }

  // Everything encoded: now write, each file atomically.
  step("write", 0, assets.size());
  std::error_code ec;
  std::filesystem::create_directories(settings.output_dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create: {}", settings.output_dir.string(), ec.message()));
  const std::string stem = settings.scene.stem().string();
  for (std::size_t m = 0; m < assets.size(); ++m) {
    const std::string name = settings.methods.size() == 1
                                 ? stem + ".slf"
                                 : fmt::format("{}.{}.slf", stem, method_name(settings.methods[m]));
    const std::filesystem::path path = settings.output_dir / name;
    write_slf(path, assets[m]);
    report.outputs.push_back(path);
    step("write", m + 1, assets.size());
  }
  report.total_seconds = seconds_since(start);
  return report;
}

std::string cook_report_json(const CookReport& report) {
  using nlohmann::json;
  json j;
  j["import_seconds"] = report.import_seconds;
  j["total_seconds"] = report.total_seconds;
  j["warnings"] = report.warnings;
  for (const auto& p : report.outputs) j["outputs"].push_back(p.string());
  for (const CookObjectReport& o : report.objects) {
    json jo{{"name", o.name}, {"placement", o.placement}, {"hrdfs", o.hrdfs}, {"cache_hit", o.cache_hit},
            {"bake_seconds", o.bake_seconds}};
    for (const auto& e : o.encodings) {
      json je{{"method", std::string(method_name(e.method))}, {"raw_bytes", e.raw_bytes}, {"seconds", e.seconds}};
      static constexpr const char* names[3] = {"Y", "Cb", "Cr"};
      for (int p = 0; p < 3; ++p)
        je["planes"][names[p]] = {{"bytes", e.bytes[p]},
                                  {"psnr_eq5", finite_or_max(e.planes[p].psnr_eq5)},
                                  {"psnr", finite_or_max(e.planes[p].psnr)},
                                  {"rmse", e.planes[p].rmse}};
      je["rgb"] = {{"psnr_eq5", finite_or_max(e.rgb.psnr_eq5)}, {"psnr", finite_or_max(e.rgb.psnr)}};
      jo["encodings"].push_back(je);
    }
    j["objects"].push_back(jo);
  }
  return j.dump(2);
}

} // namespace slf::cook
