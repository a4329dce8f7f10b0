// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/cook/cook.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cluster_cache.h"
#include "encoding_cache.h"
#include "raw_slf_store.h"
#include "slf/cook/trace/embree_scene.h"
#include "slf/cook/trace/lights.h"
#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/encode/codecs/ceob.h"
#include "slf/cook/common/cache_folder.h"
#include "slf/cook/cook/cooked_gltf.h"
#include "slf/cook/bake/raw_slf_cache.h"
#include "slf/cook/write/slf_writer.h"

namespace slf::cook {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }


[[noreturn]] void bad_setting(const std::string& where, const std::string& what) {
  throw CookError(CookErrorKind::invalid_arguments, "settings", where, what);
}

template <class T>
void in_range(const std::string& where, T v, T lo, T hi) {
  if (v < lo || v > hi) bad_setting(where, fmt::format("{} is out of range [{}, {}]", v, lo, hi));
}

void check_sparsity(const std::string& where, const std::array<std::uint32_t, 3>& t) {
  for (int p = 0; p < 3; ++p) in_range<std::uint32_t>(fmt::format("{}[{}]", where, p), t[p], 1, kMaxSparsity);
}

void check_target(const std::string& scope, const QualityTarget& t) {
  const std::string where = scope + target_key(t.kind);
  if (t.kind == QualityTarget::Kind::psnr) {
    if (!(t.value > 0.0 && t.value <= kMaxTargetPsnr))
      bad_setting(where, fmt::format("{} dB is out of range (0, {}]", t.value, kMaxTargetPsnr));
  } else if (!(t.value >= 1.0 && t.value <= kMaxBudget) || t.value != std::floor(t.value)) {
    bad_setting(where, fmt::format("{} bytes is not a whole number in [1, {}]", t.value, kMaxBudget));
  }
}

// The settings of one object: the scene-wide ones with its overrides applied.
struct ObjectSettings {
  std::size_t clusters;
  std::optional<std::uint32_t> exemplars;
  std::optional<std::array<std::uint32_t, 3>> sparsity; // unset: the defaults (encode_params)
  double epsilon;
  std::optional<QualityTarget> target;
  double train_fraction;
  bool chroma_subsample;
  std::optional<Method> method; // the object's own, for every asset
  BakeParams bake;
};

ObjectSettings object_settings(const CookSettings& s, const std::string& name) {
  ObjectSettings o{s.clusters,       s.exemplars,        s.sparsity, s.epsilon, s.target,
                   s.train_fraction, s.chroma_subsample, std::nullopt, s.bake};
  o.bake.seed = s.seed;
  o.bake.threads = s.threads;
  const auto it = s.objects.find(name);
  if (it == s.objects.end()) return o;
  const ObjectOverrides& v = it->second;
  if (v.clusters) o.clusters = *v.clusters;
  if (v.exemplars) o.exemplars = *v.exemplars;
  if (v.sparsity) o.sparsity = *v.sparsity;
  if (v.epsilon) o.epsilon = *v.epsilon;
  // An object's own target replaces the scene's; its own error (without a target of its own)
  // opts it out of the scene's: the object keeps that epsilon.
  if (v.target) o.target = v.target;
  else if (v.epsilon) o.target.reset();
  if (v.train_fraction) o.train_fraction = *v.train_fraction;
  if (v.chroma_subsample) o.chroma_subsample = *v.chroma_subsample;
  o.method = v.method;
  if (v.spp) o.bake.incident_samples = *v.spp;
  return o;
}

ObjectEncodeParams encode_params(const CookSettings& s, const ObjectSettings& o, Method method, std::size_t n) {
  ObjectEncodeParams p;
  p.method = method;
  const Codec& codec = codec_for(method);
  // A RawSlf with fewer HRDFs than tau cannot be clustered into tau groups: such small objects
  // get as many clusters as they have HRDFs (the cook warns). A codec that does not cluster (SH)
  // encodes each plane as one cluster whatever tau is, so its parameters (the file's record, the
  // encoding cache's key) say 1: a change of tau leaves its encoding and its cache entry as they
  // are (the editor re-encoded SH on every change of tau).
  p.clusters = codec.uses_clusters() ? std::min(o.clusters, n) : 1;
  p.options = {.seed = s.seed, .threads = s.threads, .round_to_fp16 = true};
  for (int plane = 0; plane < 3; ++plane) {
    CodecParams& c = p.planes[plane].codec;
    c = codec.resolve({.t = o.sparsity ? std::optional((*o.sparsity)[plane]) : std::nullopt,
                       .k = o.exemplars,
                       .default_t = kDefaultSparsity[plane],
                       .epsilon = o.epsilon});
    c.storage_fp16 = true;
    // Only CEOB trains on a sample; the other methods keep their default, and so their cache keys.
    if (method == Method::ceob) {
      c.train_fraction = o.train_fraction;
      c.anneal = !s.ceob_preview;
      c.cluster_means = s.cluster_means;
    }
    p.planes[plane].subsample_2x = plane > 0 && o.chroma_subsample;
  }
  return p;
}


PlaneMetrics metrics_of(const CookMetrics& m) {
  PlaneMetrics p;
  p.psnr_eq5 = m.psnr_eq5;
  p.psnr = m.psnr;
  p.rmse = m.rmse;
  return p;
}

// Where a RawSlf or encoding comes from for one object.
struct ObjectWork {
  ObjectSamples samples;
  ObjectSettings settings;
  RawSlfCacheKey raw_key{};
  bool baked = false; // the store holds its RawSlf
  // The RawSlf's shape and peak, known while its values are in the store (raw_slf_store.h).
  std::size_t n = 0;
  int m1 = 0, m2 = 0;
  float peak = 1.0f;
  // The values, while a stage works on the object (Cook::hold).
  std::shared_ptr<const RawSlf> raw;
  ObjectClusters clusters;
};

} // namespace

void check_cook_settings(const CookSettings& s) {
  if (s.methods.empty()) bad_setting("method", "no method given");
  for (std::size_t i = 0; i < s.methods.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (s.methods[i] == s.methods[j]) bad_setting("method", fmt::format("'{}' is given twice", method_name(s.methods[i])));
  if (s.output_dir.empty()) bad_setting("output", "no output folder given");
  if (s.cache_limit_mb > 0 && s.cache_dir.empty()) bad_setting("cache_limit_mb", "a cache limit needs a cache folder (\"cache\", --cache)");
  check_cook_values(s);
}

void check_cook_values(const CookSettings& s) {
  in_range<std::size_t>("clusters", s.clusters, 1, kMaxClusters);
  if (s.exemplars) in_range<std::uint32_t>("exemplars", *s.exemplars, 1, kMaxExemplars);
  if (s.sparsity) check_sparsity("sparsity", *s.sparsity);
  if (!(s.epsilon >= 0.0 && s.epsilon <= 1.0)) bad_setting("error", fmt::format("{} is out of range [0, 1]", s.epsilon));
  if (!(s.train_fraction > 0.0 && s.train_fraction <= 1.0))
    bad_setting("train_fraction", fmt::format("{} is out of range (0, 1]", s.train_fraction));
  if (s.target) check_target("", *s.target);
  in_range("lod_levels", s.lod_levels, 1, kMaxLodLevels);
  in_range("angular", s.bake.m1, 1, kMaxAngular);
  in_range("angular", s.bake.m2, 1, kMaxAngular);
  in_range("spp", s.bake.incident_samples, 1, kMaxSpp);
  in_range("resolution", s.placement.resolution, kMinPlacementResolution, kMaxPlacementResolution);
  in_range("threads", s.threads, 0, 1024);
  in_range<std::size_t>("memory_budget_mb", s.memory_budget_mb, 0, kMaxMemoryBudgetMb);
  in_range<std::size_t>("cache_limit_mb", s.cache_limit_mb, 0, kMaxCacheLimitMb);
  for (const auto& [name, o] : s.objects) {
    const std::string at = "objects." + name;
    if (o.resolution) in_range(at + ".resolution", *o.resolution, kMinPlacementResolution, kMaxPlacementResolution);
    if (o.spp) in_range(at + ".spp", *o.spp, 1, kMaxSpp);
    if (o.clusters) in_range<std::size_t>(at + ".clusters", *o.clusters, 1, kMaxClusters);
    if (o.exemplars) in_range<std::uint32_t>(at + ".exemplars", *o.exemplars, 1, kMaxExemplars);
    if (o.sparsity) check_sparsity(at + ".sparsity", *o.sparsity);
    if (o.epsilon && !(*o.epsilon >= 0.0 && *o.epsilon <= 1.0))
      bad_setting(at + ".error", fmt::format("{} is out of range [0, 1]", *o.epsilon));
    if (o.target) check_target(at + ".", *o.target);
    if (o.train_fraction && !(*o.train_fraction > 0.0 && *o.train_fraction <= 1.0))
      bad_setting(at + ".train_fraction", fmt::format("{} is out of range (0, 1]", *o.train_fraction));
  }
}

namespace {

// One cook: the stages of cook_scene as member functions, in data-flow order, sharing the
// scene, the per-object work and the report. Each stage times itself into the report.
class Cook {
public:
  Cook(const CookSettings& settings, const Progress& progress)
      : s_(settings), progress_(progress), scene_file_(settings.scene.string()), cached_(!settings.cache_dir.empty()),
        store_(settings.cache_dir, settings.output_dir, settings.memory_budget_mb << 20),
        memo_(std::make_shared<CeobMemoUse>(cached_ ? settings.cache_dir : std::filesystem::path())) {
    static_assert(sizeof(std::size_t) >= 8, "the memory budget in bytes needs a 64-bit size_t (kMaxMemoryBudgetMb << 20)");
  }

  CookReport run() {
    const auto start = Clock::now();
    const fs::file_time_type started = fs::file_time_type::clock::now();
    import_scene();
    place();
    bake();
    plan_encodings();
    cluster();
    encode();
    write();
    if (cached_) keep_cache_within_limit(started);
    report_.raw_on_disk = store_.on_disk();
    report_.raw_reads = store_.reads();
    report_.total_seconds = seconds_since(start);
    return std::move(report_);
  }

private:
  struct Job { // one object encoded with one method
    std::size_t object, method;
    ObjectEncodeParams params;
    RawSlfCacheKey key{};
    std::optional<SlfObject> cached;
    std::optional<QualityTarget> target; // the target mode: params are the search's start
  };

  void step(const char* stage, const std::string& item, std::size_t done, std::size_t total) const {
    if (progress_ && !progress_({stage, item, done, total})) throw Cancelled();
  }
  [[noreturn]] void object_error(const ObjectWork& w, const std::exception& e) const {
    throw CookError(CookErrorKind::invalid_arguments, scene_file_, fmt::format("object '{}'", w.samples.name), e.what());
  }

  void import_scene() {
    const auto t0 = Clock::now();
    step("import", s_.scene.filename().string(), 0, 1);
    try {
      ImportOptions options;
      options.environment = s_.environment;
      scene_ = import_gltf(s_.scene, options);
    } catch (const ImportError& e) {
      // The importer's message starts with the file name; the error carries the path as given.
      std::string what = e.what();
      const std::string prefix = s_.scene.filename().string() + ": ";
      if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
      throw CookError(CookErrorKind::invalid_input, scene_file_, "", what);
    }
    for (const ImportWarning& w : scene_.warnings) report_.warnings.push_back(w.message);
    report_.dependencies = scene_.files;
    if (!s_.config_file.empty()) report_.dependencies.push_back(fs::absolute(s_.config_file));
    report_.import_seconds = seconds_since(t0);
    step("import", s_.scene.filename().string(), 1, 1);
  }

  // Checks the per-object overrides against the scene, then places every object's samples.
  void place() {
    const auto t0 = Clock::now();
    std::set<std::string> names;
    for (const Mesh& m : scene_.meshes) names.insert(m.name);
    PlacementOptions placement = s_.placement;
    for (const auto& [name, o] : s_.objects) {
      if (!names.count(name)) {
        std::string known;
        for (const std::string& n : names) known += (known.empty() ? "" : ", ") + ("'" + n + "'");
        throw CookError(CookErrorKind::invalid_arguments, s_.config_file.empty() ? scene_file_ : s_.config_file.string(),
                        "objects." + name,
                        fmt::format("no object of that name in the scene (objects: {})", known.empty() ? "none" : known));
      }
      if (o.resolution) placement.resolution_overrides[name] = *o.resolution;
    }
    step("place", "", 0, 1);
    PlacementReport placement_report;
    std::vector<ObjectSamples> placed;
    try {
      placed = place_samples(scene_, placement, &placement_report);
    } catch (const std::invalid_argument& e) {
      throw CookError(CookErrorKind::invalid_input, scene_file_, "placement", e.what());
    }
    for (std::size_t o = 0; o < placed.size(); ++o) {
      CookObjectReport r;
      r.name = placed[o].name;
      r.placement = placement_report.objects[o].reason;
      r.resolution = placement_report.objects[o].width;
      r.hrdfs = placed[o].points.size();
      report_.objects.push_back(r);
      ObjectWork w;
      w.settings = object_settings(s_, placed[o].name);
      w.samples = std::move(placed[o]);
      work_.push_back(std::move(w));
    }
    // A scene with nothing left to bake (every triangle dropped or degenerate) is an error, not
    // an empty asset written over the previous one with exit 0.
    std::size_t samples = 0;
    for (const ObjectWork& w : work_) samples += w.samples.points.size();
    double area = 0.0; // vertex placement samples the vertices even of zero-area triangles
    for (const Mesh& m : scene_.meshes)
      for (const Primitive& p : m.primitives)
        for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3)
          area += glm::length(glm::cross(p.positions[p.indices[i + 1]] - p.positions[p.indices[i]],
                                         p.positions[p.indices[i + 2]] - p.positions[p.indices[i]]));
    if (samples == 0 || !(area > 0.0)) {
      const ImportStats& st = scene_.stats;
      throw CookError(CookErrorKind::invalid_input, scene_file_, "",
                      fmt::format("nothing to cook: no triangle with an area ({} triangles imported, {} dropped for NaN "
                                  "or Inf positions, {} primitives skipped)",
                                  st.triangles, st.dropped_nonfinite_triangles, st.skipped_primitives));
    }
    report_.place_seconds = seconds_since(t0);
    step("place", "", 1, 1);
  }

  // Each object's RawSlf from the cache, or baked (and then stored in the cache).
  void bake() {
    const auto t0 = Clock::now();
    const EmbreeScene geometry(scene_);
    const Lights lights(geometry);
    std::size_t total = 0;
    std::vector<std::size_t> to_bake;
    for (std::size_t o = 0; o < work_.size(); ++o) {
      ObjectWork& w = work_[o];
      if (w.samples.points.empty()) continue;
      w.raw_key = raw_slf_cache_key(scene_, w.samples, w.settings.bake);
      if (cached_) {
        report_.objects[o].bake_cache_entry = raw_slf_cache_path(s_.cache_dir, w.raw_key);
        if (RawSlfCacheLoad hit = load_raw_slf(s_.cache_dir, w.raw_key); hit.slf) {
          keep(o, std::move(*hit.slf), true);
          report_.objects[o].cache_hit = true;
          continue;
        }
      }
      to_bake.push_back(o);
      total += w.samples.points.size();
    }
    std::size_t done = 0;
    step("bake", "", 0, total);
    for (const std::size_t o : to_bake) {
      ObjectWork& w = work_[o];
      const auto object_start = Clock::now();
      RawSlf raw;
      try {
        raw = bake_slf(geometry, lights, w.samples, w.settings.bake, [&](const ProgressInfo& info) {
          return !progress_ || progress_({"bake", w.samples.name, done + info.done, total});
        });
      } catch (const std::invalid_argument& e) {
        object_error(w, e);
      }
      done += w.samples.points.size();
      ++report_.bakes;
      report_.objects[o].bake_seconds = seconds_since(object_start);
      if (cached_) {
        try {
          store_raw_slf(s_.cache_dir, w.raw_key, raw);
        } catch (const std::exception& e) {
          throw CookError(CookErrorKind::io, s_.cache_dir.string(), "RawSlf cache", e.what());
        }
      }
      keep(o, std::move(raw), cached_);
    }
    step("bake", "", total, total);
    report_.bake_seconds = seconds_since(t0);
  }

  // CEOB's annealing memo keeps its entries in the cache folder too, for later cooks and editor
  // sessions, and counts for the report (ceob.h, CeobMemoUse): one per cook, so that cooks
  // running side by side in one process (the editor's encode and its Cook button) keep apart.
  ObjectEncodeParams with_memo(ObjectEncodeParams p) const {
    if (p.method == Method::ceob)
      for (PlaneParams& plane : p.planes) plane.codec.ceob_memo = memo_;
    return p;
  }

  // Hands object o's RawSlf to the store (in memory within the budget, else on disk).
  void keep(std::size_t o, RawSlf raw, bool in_cache) {
    ObjectWork& w = work_[o];
    w.n = raw.n;
    w.m1 = raw.planes[0].m1;
    w.m2 = raw.planes[0].m2;
    w.peak = raw.peak;
    try {
      store_.put(o, w.raw_key, std::move(raw), in_cache);
    } catch (const std::exception& e) {
      throw CookError(CookErrorKind::io, s_.output_dir.string(), fmt::format("object '{}'", w.samples.name), e.what());
    }
    w.baked = true;
  }

  // Makes object o's RawSlf available as work_[o].raw (read back from disk where it is not in
  // memory) until release(o).
  void hold(std::size_t o) {
    ObjectWork& w = work_[o];
    if (w.raw) return;
    try {
      w.raw = store_.get(o);
    } catch (const std::runtime_error& e) {
      throw CookError(CookErrorKind::io, store_.file_of(o).string(), fmt::format("object '{}'", w.samples.name), e.what());
    }
  }
  void release(std::size_t o) { work_[o].raw.reset(); }

  // One job per (baked object, method), each looked up in the encoding cache.
  void plan_encodings() {
    needs_clusters_.assign(work_.size(), false);
    for (std::size_t o = 0; o < work_.size(); ++o) {
      const ObjectWork& w = work_[o];
      if (!w.baked) continue;
      for (std::size_t m = 0; m < s_.methods.size(); ++m) {
        // An object's own method replaces each listed one; it is encoded once (encode()).
        const Method method = w.settings.method.value_or(s_.methods[m]);
        Job j{o, m, with_memo(encode_params(s_, w.settings, method, w.n)), {}, std::nullopt, w.settings.target};
        if (m == 0 && w.n < w.settings.clusters) // whichever method comes first (SH records 1 cluster)
          report_.warnings.push_back(fmt::format("object '{}': {} HRDFs, fewer than tau = {}: clustered into {}",
                                                 w.samples.name, w.n, w.settings.clusters, w.n));
        // A target's trials are looked up one by one as the search reaches them, and an object
        // with its own method is served by its first job (encode()).
        const bool served = j.target || (w.settings.method && m > 0);
        if (cached_ && !served) {
          j.key = detail::encoding_cache_key(w.raw_key, j.params);
          j.cached = load_cached(w, j.key);
        }
        if (!j.cached && !(w.settings.method && m > 0) && codec_for(method).uses_clusters()) needs_clusters_[o] = true;
        jobs_.push_back(std::move(j));
      }
    }
  }

  // Clusters once per object that some missing encoding needs; shared by every method.
  void cluster() {
    const auto t0 = Clock::now();
    const auto total = static_cast<std::size_t>(std::count(needs_clusters_.begin(), needs_clusters_.end(), true));
    std::size_t done = 0;
    step("cluster", "", 0, total);
    for (std::size_t o = 0; o < work_.size(); ++o) {
      if (!needs_clusters_[o]) continue;
      ObjectWork& w = work_[o];
      const auto object_start = Clock::now();
      // Clusters depend on tau, subsampling and seed only: any job of this object that clusters
      // gives them (not SH's, whose parameters say one cluster).
      const auto job = std::find_if(jobs_.begin(), jobs_.end(), [&](const Job& j) {
        return j.object == o && codec_for(j.params.method).uses_clusters();
      });
      // The clustering cache first: a change of codec parameters alone keeps the clusters.
      std::optional<ObjectClusters> cached;
      RawSlfCacheKey key;
      std::array<std::size_t, 3> sizes{};
      if (cached_) {
        key = detail::cluster_cache_key(w.raw_key, job->params);
        sizes.fill(w.n); // one id per HRDF, subsampled or not
        cached = detail::load_clusters(s_.cache_dir, key, sizes, job->params.clusters);
      }
      if (cached) {
        w.clusters = std::move(*cached);
      } else {
        hold(o);
        try {
          w.clusters = cluster_object(*w.raw, job->params, [&](int) { step("cluster", w.samples.name, done, total); });
        } catch (const std::invalid_argument& e) {
          object_error(w, e);
        }
        release(o);
        ++report_.clusterings;
        if (cached_) {
          try {
            detail::store_clusters(s_.cache_dir, key, w.clusters);
          } catch (const std::exception& e) {
            throw CookError(CookErrorKind::io, s_.cache_dir.string(), "clustering cache", e.what());
          }
        }
      }
      report_.objects[o].cluster_seconds = seconds_since(object_start);
      step("cluster", w.samples.name, ++done, total);
    }
    if (total == 0) step("cluster", "", 0, 0);
    report_.cluster_seconds = seconds_since(t0);
  }

  // One encoding of an object: encoded (and then cached) and made the asset's object.
  SlfObject encode_fresh(const ObjectWork& w, const ObjectEncodeParams& params, const RawSlfCacheKey& key,
                         const std::string& item, std::size_t i, double& seconds) {
    const Method method = params.method;
    EncodedObject encoded;
    try {
      // Per plane, a chance to cancel: a large object's encoding takes a while.
      encoded = encode_object(*w.raw, params, w.clusters, [&](int) { step("encode", item, i, jobs_.size()); });
    } catch (const std::invalid_argument& e) {
      object_error(w, e);
    } catch (const std::logic_error& e) {
      throw CookError(CookErrorKind::internal, scene_file_, fmt::format("object '{}' {}", w.samples.name, method_name(method)),
                      e.what());
    } catch (const Cancelled&) {
      throw;
    } catch (const std::runtime_error& e) { // radiance beyond fp16: the scene's units
      throw CookError(CookErrorKind::invalid_input, scene_file_,
                      fmt::format("object '{}' {}", w.samples.name, method_name(method)), e.what());
    }
    ++report_.encodes;
    seconds += encoded.seconds;
    SlfObject object = make_slf_object(w.samples.name, encoded, params, placement_of(w.samples), bake_info_of(w));
    if (cached_) {
      try {
        detail::store_encoding(s_.cache_dir, key, object);
      } catch (const std::exception& e) {
        throw CookError(CookErrorKind::io, s_.cache_dir.string(), "encoding cache", e.what());
      }
    }
    return object;
  }

  // A cached encoding, with the placement and bake records (not part of the cache key) set afresh.
  std::optional<SlfObject> load_cached(const ObjectWork& w, const RawSlfCacheKey& key) const {
    std::optional<SlfObject> object = detail::load_encoding(s_.cache_dir, key, w.samples.name);
    if (object) {
      object->placement = placement_of(w.samples);
      object->bake = bake_info_of(w);
    }
    return object;
  }

  // The target mode (target_search.h): each trial an ordinary encoding through the cache at
  // one knob value; the chosen trial's params replace the job's.
  SlfObject encode_to_target(Job& j, const ObjectWork& w, const std::string& item, std::size_t i,
                             CookObjectReport::Encoding& enc) {
    const Method method = j.params.method;
    const QualityTarget target = *j.target;
    std::vector<SlfObject> results; // per trial (kept: the search chooses among them at the end)
    std::vector<ObjectEncodeParams> tried;
    bool every_hit = true;
    const auto trial = [&](const ObjectSettings& o) {
      const ObjectEncodeParams params = with_memo(encode_params(s_, o, method, w.n));
      step("encode", fmt::format("{}, {} trial {}", item, target_key(target.kind), results.size() + 1), i, jobs_.size());
      RawSlfCacheKey key{};
      std::optional<SlfObject> object;
      if (cached_) {
        key = detail::encoding_cache_key(w.raw_key, params);
        object = load_cached(w, key);
      }
      if (!object) {
        every_hit = false;
        object = encode_fresh(w, params, key, item, i, enc.seconds);
      }
      TargetTrial t;
      t.psnr = object->rgb.psnr_eq5;
      for (const SlfPlane& plane : object->planes) t.bytes += plane.metrics.bytes;
      results.push_back(std::move(*object));
      tried.push_back(params);
      return t;
    };
    TargetSearch search;
    if (method == Method::ceob) {
      const std::size_t values = static_cast<std::size_t>(w.m1) * static_cast<std::size_t>(w.m2);
      search = search_epsilon(target, values, [&](double epsilon) {
        ObjectSettings o = w.settings;
        o.epsilon = epsilon;
        return trial(o);
      });
    } else {
      // t as the method resolved it is the cap; Cb and Cr keep their ratio to Y's t.
      std::array<std::uint32_t, 3> cap{};
      for (int p = 0; p < 3; ++p) cap[p] = j.params.planes[p].codec.t;
      search = search_sparsity(target, cap[0], [&](std::uint32_t t) {
        ObjectSettings o = w.settings;
        std::array<std::uint32_t, 3> sparsity{t, 0, 0};
        for (int p = 1; p < 3; ++p) {
          const double scaled = std::round(static_cast<double>(t) * cap[p] / static_cast<double>(cap[0]));
          sparsity[p] = std::clamp<std::uint32_t>(static_cast<std::uint32_t>(scaled), 1, cap[p]);
        }
        o.sparsity = sparsity;
        return trial(o);
      });
    }
    j.params = tried[search.chosen];
    enc.cache_hit = every_hit;
    enc.target = CookObjectReport::Encoding::Target{target, search.trials, search.met};
    if (!search.met) {
      const TargetTrial& r = search.result();
      report_.warnings.push_back(
          target.kind == QualityTarget::Kind::psnr
              ? fmt::format("object '{}' {}: target PSNR {} dB not reached; the best of {} trials has {:.2f} dB", w.samples.name,
                            method_name(method), target.value, search.trials.size(), r.psnr)
              : fmt::format("object '{}' {}: budget of {} bytes not met; the smallest of {} trials has {} bytes", w.samples.name,
                            method_name(method), target.value, search.trials.size(), r.bytes));
    }
    return std::move(results[search.chosen]);
  }

  // Every job: from the cache, encoded (and then cached) or searched (the target mode),
  // measured per LOD level, and added to its method's asset.
  void encode() {
    const auto t0 = Clock::now();
    assets_.assign(s_.methods.size(), SlfAsset{});
    asset_object_.assign(s_.methods.size(), std::vector<std::uint32_t>(work_.size(), 0));
    step("encode", "", 0, jobs_.size());
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
      Job& j = jobs_[i];
      const ObjectWork& w = work_[j.object];
      const Method method = j.params.method;
      const std::string item = fmt::format("{} {}", w.samples.name, method_name(method));
      CookObjectReport::Encoding enc;
      enc.method = method;

      SlfObject object;
      // An object with its own method has the same job for every listed method: the first one's
      // result serves the others.
      const auto begin = jobs_.begin(), here = jobs_.begin() + static_cast<std::ptrdiff_t>(i);
      const auto same = std::find_if(begin, here, [&](const Job& k) { return k.object == j.object && k.params.method == method; });
      if (w.settings.method && same != here) {
        j.params = same->params;
        CookObjectReport::Encoding shared = report_.objects[j.object].encodings[same->method];
        shared.seconds = 0.0; // encoded once, for the first listed method
        report_.objects[j.object].encodings.push_back(std::move(shared));
        asset_object_[j.method][j.object] = static_cast<std::uint32_t>(assets_[j.method].objects.size());
        assets_[j.method].objects.push_back(assets_[same->method].objects[asset_object_[same->method][j.object]]);
        step("encode", item, i + 1, jobs_.size());
        continue;
      }
      // Jobs come object by object (plan_encodings): each object's RawSlf is held for its jobs.
      if (i > 0 && jobs_[i - 1].object != j.object) release(jobs_[i - 1].object);
      hold(j.object);
      enc.raw_bytes = raw_bytes_fp16(*w.raw);
      if (j.target) {
        object = encode_to_target(j, w, item, i, enc);
      } else if (j.cached) {
        object = std::move(*j.cached);
        enc.cache_hit = true;
      } else {
        object = encode_fresh(w, j.params, j.key, item, i, enc.seconds);
      }
      enc.clusters = j.params.clusters;
      for (int p = 0; p < 3; ++p) enc.k[p] = j.params.planes[p].codec.k;
      for (int p = 0; p < 3; ++p) enc.sparsity[p] = j.params.planes[p].codec.t;
      enc.epsilon = j.params.planes[0].codec.epsilon; // as the method took it (Codec::resolve)
      std::array<EncodedPlane, 3> planes;
      for (int p = 0; p < 3; ++p) {
        enc.k_used[p] = object.planes[p].encoded.atoms;
        const EncodedPlane& e = object.planes[p].encoded;
        enc.mean_coefficients[p] = e.n() > 0 ? static_cast<double>(e.coefficients.size()) / static_cast<double>(e.n()) : 0.0;
        enc.planes[p] = metrics_of(object.planes[p].metrics);
        enc.bytes[p] = object.planes[p].metrics.bytes;
        planes[p] = object.planes[p].encoded;
      }
      enc.rgb = metrics_of(object.rgb);
      enc.lod = measure_lod_levels(*w.raw, planes, s_.lod_levels);
      report_.objects[j.object].encodings.push_back(std::move(enc));
      asset_object_[j.method][j.object] = static_cast<std::uint32_t>(assets_[j.method].objects.size());
      assets_[j.method].objects.push_back(std::move(object));
      step("encode", item, i + 1, jobs_.size());
    }
    for (ObjectWork& w : work_) w.raw.reset();
    report_.ceob_anneals = memo_->anneals;
    report_.ceob_anneal_hits = memo_->memory_hits + memo_->disk_hits;
    report_.ceob_anneal_disk_hits = memo_->disk_hits;
    if (const std::size_t failed = memo_->disk_write_failures; failed > 0)
      report_.warnings.push_back(fmt::format("{} CEOB annealing entries could not be written to the cache ({}); a later cook "
                                             "anneals those clusters again",
                                             failed, memo_->first_write_failure()));
    report_.encode_seconds = seconds_since(t0);
  }

  // The cache folder within CookSettings::cache_limit_mb, least recently used entries first out
  // (cache_folder.h), after the outputs are written: a cook that fails or is cancelled prunes
  // nothing. Spared: every entry this cook used (all of them written or marked used since it
  // started, less a margin for file times that lag the clock) and any used in the last hour, so
  // that a concurrent cook, which marks its entries each time it reads one back, keeps them.
  void keep_cache_within_limit(fs::file_time_type started) {
    using namespace std::chrono_literals;
    const fs::file_time_type spared_since = std::min(started - 2s, fs::file_time_type::clock::now() - 1h);
    const std::uint64_t limit = s_.cache_limit_mb > 0 ? std::uint64_t{s_.cache_limit_mb} << 20 : UINT64_MAX;
    const CachePruneReport pruned = prune_cache(s_.cache_dir, limit, spared_since);
    report_.cache_entries = pruned.entries - pruned.removed_entries;
    report_.cache_bytes = pruned.bytes_after();
    report_.cache_pruned_entries = pruned.removed_entries;
    report_.cache_pruned_bytes = pruned.removed_bytes;
    for (const std::string& f : pruned.failures) report_.warnings.push_back("cache limit: " + f);
    if (pruned.bytes_after() > limit)
      report_.warnings.push_back(fmt::format("the cache folder {} holds {:.1f} MiB, over its limit of {} MiB: the rest are "
                                             "entries this cook or another in the last hour used",
                                             s_.cache_dir.string(), static_cast<double>(pruned.bytes_after()) / (1 << 20),
                                             s_.cache_limit_mb));
  }

  // Stages every output (the .slf and cooked glTF per method, the glTF's resources once),
  // then commits them all: a failure before the commit leaves every existing output as it was.
  void write() {
    const auto t0 = Clock::now();
    std::error_code ec;
    fs::create_directories(s_.output_dir, ec);
    if (ec) throw CookError(CookErrorKind::io, s_.output_dir.string(), "", "cannot create the folder: " + ec.message());
    const std::string stem = s_.scene.stem().string();
    std::vector<StagedFile> staged;
    const std::size_t files = assets_.size() * (s_.write_gltf ? 2 : 1);
    std::size_t written = 0;
    step("write", "", 0, files);
    std::vector<bool> in_asset(work_.size());
    for (std::size_t o = 0; o < work_.size(); ++o) in_asset[o] = work_[o].baked;
    for (std::size_t m = 0; m < assets_.size(); ++m) {
      const std::string base = s_.methods.size() == 1 ? stem : fmt::format("{}.{}", stem, method_name(s_.methods[m]));
      const fs::path slf_path = s_.output_dir / (base + ".slf");
      try {
        const std::vector<std::byte> bytes = serialize_slf(assets_[m]);
        staged.emplace_back(slf_path, bytes);
      } catch (const std::invalid_argument& e) {
        throw CookError(CookErrorKind::internal, slf_path.string(), "", e.what());
      } catch (const std::runtime_error& e) {
        throw CookError(CookErrorKind::io, slf_path.string(), "", e.what());
      }
      step("write", slf_path.filename().string(), ++written, files);
      if (!s_.write_gltf) continue;
      std::string gltf_name;
      try {
        CookedGltfInput input{&scene_, in_asset, asset_object_[m], slf_path.filename().string(), s_.methods[m],
                              s_.lod_levels};
        std::vector<StagedFile> files_of_scene = stage_cooked_gltf(input, s_.output_dir, base);
        gltf_name = files_of_scene.front().target().filename().string();
        for (StagedFile& f : files_of_scene) {
          // Several methods share the scene's buffers and images: copy each once.
          const bool again =
              std::any_of(staged.begin(), staged.end(), [&](const StagedFile& g) { return g.target() == f.target(); });
          if (!again) staged.push_back(std::move(f));
        }
      } catch (const std::invalid_argument& e) {
        // stage_cooked_gltf's messages start with the file they concern (the scene or a resource).
        throw CookError(CookErrorKind::invalid_arguments, "", "", e.what());
      } catch (const std::exception& e) {
        throw CookError(CookErrorKind::io, "", "", e.what());
      }
      step("write", gltf_name, ++written, files);
    }
    for (StagedFile& f : staged) {
      try {
        f.commit();
      } catch (const std::exception& e) {
        throw CookError(CookErrorKind::io, f.target().string(), "", e.what());
      }
      report_.outputs.push_back(f.target());
    }
    report_.write_seconds = seconds_since(t0);
  }

  static Placement placement_of(const ObjectSamples& samples) {
    Placement where;
    where.kind = samples.kind;
    where.width = static_cast<std::uint32_t>(samples.width);
    where.height = static_cast<std::uint32_t>(samples.height);
    where.uv_set = static_cast<std::uint32_t>(samples.uv_set);
    if (samples.kind == PlacementKind::vertex) where.vertex_count = samples.lookup.size();
    where.lookup = samples.lookup; // the texel/vertex -> HRDF map (format 1.1)
    return where;
  }
  static BakeInfo bake_info_of(const ObjectWork& w) {
    return {.m1 = static_cast<std::uint32_t>(w.settings.bake.m1),
            .m2 = static_cast<std::uint32_t>(w.settings.bake.m2),
            .spp = static_cast<std::uint32_t>(w.settings.bake.incident_samples),
            .seed = w.settings.bake.seed,
            .peak = w.peak};
  }

  const CookSettings& s_;
  const Progress& progress_;
  const std::string scene_file_;
  const bool cached_;
  CookReport report_;
  Scene scene_;
  std::vector<ObjectWork> work_; // per Scene mesh
  detail::RawSlfStore store_;    // every baked object's RawSlf
  std::shared_ptr<CeobMemoUse> memo_; // CEOB's annealing memo: its cache folder and counts
  std::vector<Job> jobs_;
  std::vector<bool> needs_clusters_; // per object
  std::vector<SlfAsset> assets_;     // per method
  std::vector<std::vector<std::uint32_t>> asset_object_; // [method][object]: index in that asset
};

} // namespace

CookReport cook_scene(const CookSettings& settings, const Progress& progress) {
  check_cook_settings(settings);
  return Cook(settings, progress).run();
}

} // namespace slf::cook
