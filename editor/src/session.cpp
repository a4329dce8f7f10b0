// SPDX-License-Identifier: Apache-2.0
#include "slf/editor/session.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <span>
#include <system_error>

#include <fmt/format.h>

#include "slf/cook/cook/cook_config.h"
#include "slf/cook/write/staged_file.h"

namespace slf::editor {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStateFile = "editor-state.json";

// The plane's HRDF size as encoded: chroma at half resolution when subsampled (encode_object.h).
std::size_t plane_size(const cook::CookSettings& s, int plane, bool chroma_subsample) {
  if (plane > 0 && chroma_subsample) return static_cast<std::size_t>(std::max(1, s.bake.m1 / 2)) * std::max(1, s.bake.m2 / 2);
  return static_cast<std::size_t>(s.bake.m1) * s.bake.m2;
}

void write_text(const fs::path& file, const std::string& text) {
  cook::write_file_atomically(file, std::as_bytes(std::span(text.data(), text.size())));
}

} // namespace

Session::Session(SessionOptions options) : options_(std::move(options)) {
  settings_ = options_.settings;
  settings_.scene = options_.scene;
  settings_.methods = options_.methods;
  fs::create_directories(options_.work_dir);
  if (settings_.cache_dir.empty()) {
    settings_.cache_dir = options_.work_dir / "cache";
    settings_.cache_limit_mb = options_.cache_limit_mb;
  }
  fingerprint_ = fingerprint(settings_);
  worker_ = std::make_unique<EncodeWorker>(WorkerOptions{options_.work_dir, options_.before_cook, options_.ceob_preview});
  due_ = Clock::now();
  flush();
}

Session::~Session() {
  worker_.reset(); // joins: no cook writes into work_dir after this
  std::error_code ec;
  for (const auto& preview : previews_) fs::remove_all(preview.second.encoding.settings.output_dir, ec);
  for (const fs::path& dir : retired_previews_) fs::remove_all(dir, ec);
}

std::string Session::fingerprint(const cook::CookSettings& s) const {
  cook::CookSettings f = s;
  f.methods.clear(); // per entry: its method is the entry's own
  f.cache_dir.clear();
  return cook::cook_config_json(f, {});
}

std::optional<ParamIssue> Session::validate(const cook::CookSettings& s) const {
  try {
    cook::check_cook_values(s);
  } catch (const cook::CookError& e) {
    return ParamIssue{e.where(), e.what_only()};
  }
  // Per object: its effective tau, k and t against what its HRDFs allow.
  auto check_object = [&](const std::string& at, const SceneObjectInfo& o, std::size_t clusters,
                          std::optional<std::uint32_t> k, std::optional<std::array<std::uint32_t, 3>> t,
                          bool chroma) -> std::optional<ParamIssue> {
    if (o.hrdfs > 0 && clusters > o.hrdfs)
      return ParamIssue{at + "clusters", fmt::format("tau = {} is more clusters than object '{}' has HRDFs ({})", clusters, o.name, o.hrdfs)};
    if (o.hrdfs > 0 && k && *k > o.hrdfs)
      return ParamIssue{at + "exemplars", fmt::format("k = {} is more than object '{}' has HRDFs ({}), so more than any cluster", *k, o.name, o.hrdfs)};
    if (t)
      for (int p = 0; p < 3; ++p)
        if ((*t)[p] > plane_size(s, p, chroma))
          return ParamIssue{fmt::format("{}sparsity[{}]", at, p),
                            fmt::format("t = {} is more coefficients than the plane's {} directions ({}x{}{})", (*t)[p],
                                        plane_size(s, p, chroma), s.bake.m1, s.bake.m2, p > 0 && chroma ? ", halved for chroma" : "")};
    return std::nullopt;
  };
  for (const SceneObjectInfo& o : objects_) {
    const auto it = s.objects.find(o.name);
    const cook::ObjectOverrides none;
    const cook::ObjectOverrides& ov = it == s.objects.end() ? none : it->second;
    const bool own_clusters = ov.clusters.has_value(), own_k = ov.exemplars.has_value(), own_t = ov.sparsity.has_value();
    const bool chroma = ov.chroma_subsample.value_or(s.chroma_subsample);
    // Named by the key that set the value: the object's override, else the scene-wide one (t
    // is the object's when its own t or its own chroma subsampling makes it too large).
    if (auto issue = check_object(own_clusters ? "objects." + o.name + "." : "", o, ov.clusters.value_or(s.clusters), std::nullopt,
                                  std::nullopt, chroma))
      return issue;
    if (auto issue = check_object(own_k ? "objects." + o.name + "." : "", o, 0, own_k ? ov.exemplars : s.exemplars, std::nullopt, chroma))
      return issue;
    const bool own_plane = own_t || (ov.chroma_subsample && *ov.chroma_subsample != s.chroma_subsample);
    if (auto issue = check_object(own_plane ? "objects." + o.name + "." : "", o, 0, std::nullopt, own_t ? ov.sparsity : s.sparsity, chroma))
      return issue;
  }
  if (objects_.empty() && s.sparsity)
    if (auto issue = check_object("", SceneObjectInfo{}, 0, std::nullopt, s.sparsity, s.chroma_subsample)) return issue;
  for (const auto& entry : s.objects) { // no structured binding: clang 14 cannot capture one
    const std::string& name = entry.first;
    const bool known = objects_.empty() || std::any_of(objects_.begin(), objects_.end(), [&](const SceneObjectInfo& o) { return o.name == name; });
    if (!known) return ParamIssue{"objects." + name, fmt::format("the scene has no object '{}'", name)};
  }
  return std::nullopt;
}

std::optional<ParamIssue> Session::propose(const cook::CookSettings& proposed, Clock::time_point now) {
  cook::CookSettings s = proposed;
  s.scene = settings_.scene;
  s.methods = settings_.methods;
  s.output_dir.clear();
  if (s.cache_dir.empty()) {
    s.cache_dir = settings_.cache_dir;
    s.cache_limit_mb = settings_.cache_limit_mb;
  }
  if (auto issue = validate(s)) return issue;
  if (fingerprint(s) == fingerprint_) return std::nullopt;
  undo_.push_back(settings_);
  redo_.clear();
  make_current(std::move(s), now);
  return std::nullopt;
}

bool Session::undo(Clock::time_point now) {
  if (undo_.empty()) return false;
  redo_.push_back(settings_);
  cook::CookSettings s = std::move(undo_.back());
  undo_.pop_back();
  make_current(std::move(s), now);
  return true;
}

bool Session::redo(Clock::time_point now) {
  if (redo_.empty()) return false;
  undo_.push_back(settings_);
  cook::CookSettings s = std::move(redo_.back());
  redo_.pop_back();
  make_current(std::move(s), now);
  return true;
}

void Session::set_methods(std::vector<Method> methods, Clock::time_point now) {
  if (methods.empty() || methods == options_.methods) return;
  options_.methods = std::move(methods);
  settings_.methods = options_.methods;
  schedule(now);
}

void Session::make_current(cook::CookSettings s, Clock::time_point now) {
  s.methods = options_.methods;
  settings_ = std::move(s);
  fingerprint_ = fingerprint(settings_);
  schedule(now);
}

void Session::schedule(Clock::time_point now) {
  // Methods whose encoding of these settings is in the log need no encode: show it now.
  due_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.debounce_seconds));
  const std::string& f = fingerprint_;
  for (Method m : options_.methods)
    for (auto it = log_.rbegin(); it != log_.rend(); ++it)
      if (it->encoding.method == m && it->fingerprint == f) {
        current_[m] = it->id;
        break;
      }
  ++generation_; // whatever is encoding now is stale
  while (!previews_.empty()) drop_preview(previews_.begin()->first); // of settings no longer current
  submitted_ = 0;
  cancelled_ = false;
  worker_->cancel_before(generation_);
}

void Session::cancel() {
  due_.reset();
  ++generation_;
  worker_->cancel_before(generation_);
  while (!previews_.empty()) drop_preview(previews_.begin()->first);
  cancelled_ = true;
}

void Session::flush() {
  if (!due_) return;
  due_.reset();
  const std::string& f = fingerprint_;
  std::vector<Method> missing;
  for (Method m : options_.methods) {
    const LogEntry* e = current(m);
    if (e == nullptr || e->fingerprint != f || e->preview) missing.push_back(m);
  }
  if (generation_ == 0) ++generation_;
  submitted_ = missing.size();
  if (missing.empty()) return;
  // Cheapest first, so SH and CPCA are on screen while CEOB still trains.
  std::stable_sort(missing.begin(), missing.end(), [](Method a, Method b) {
    auto cost = [](Method m) { return m == Method::sh ? 0 : m == Method::cpca ? 1 : m == Method::ksvd ? 2 : 3; };
    return cost(a) < cost(b);
  });
  worker_->submit(generation_, settings_, std::move(missing));
}

bool Session::tick(Clock::time_point now) {
  if (due_ && now >= *due_) flush();
  bool changed = false;
  for (Encoding& e : worker_->take_results()) {
    if (e.generation != generation_) continue; // stale: a newer change is pending
    const Method m = e.method;
    if (e.preview) {
      drop_preview(m);
      LogEntry entry = make_entry(std::move(e));
      entry.id = kPreviewId | next_preview_id_++;
      previews_.emplace(m, std::move(entry));
    } else {
      add_to_log(std::move(e));
      current_[m] = log_.back().id;
      drop_preview(m); // the trained encoding replaces it
    }
    changed = true;
  }
  for (EncodeFailure& f : worker_->take_failures())
    if (f.generation == generation_) failures_.push_back(std::move(f));
  return changed;
}

void Session::drop_preview(Method m) {
  const auto it = previews_.find(m);
  if (it == previews_.end()) return;
  // Its folder goes later, not now: a view (or the scene's geometry, loaded from the first
  // encoding shown) may still be reading it on its own thread. Past kRetiredPreviews dropped
  // ones, the oldest is long replaced everywhere.
  retired_previews_.push_back(it->second.encoding.settings.output_dir);
  previews_.erase(it);
  while (retired_previews_.size() > kRetiredPreviews) {
    std::error_code ec;
    fs::remove_all(retired_previews_.front(), ec);
    retired_previews_.pop_front();
  }
}

LogEntry Session::make_entry(Encoding e) {
  LogEntry entry;
  entry.preview = e.preview;
  entry.fingerprint = fingerprint(e.settings);
  double y = 0.0, rgb = 0.0;
  std::size_t n = 0;
  for (const cook::CookObjectReport& o : e.report.objects)
    for (const auto& enc : o.encodings) {
      entry.bytes += enc.total_bytes();
      entry.raw_bytes += enc.raw_bytes;
      y += enc.planes[0].psnr_eq5;
      rgb += enc.rgb.psnr_eq5;
      entry.encode_seconds += enc.seconds;
      ++n;
    }
  entry.encode_seconds += e.report.cluster_seconds;
  entry.psnr_eq5_y = n ? y / static_cast<double>(n) : 0.0;
  entry.psnr_eq5_rgb = n ? rgb / static_cast<double>(n) : 0.0;
  if (objects_.empty())
    for (const cook::CookObjectReport& o : e.report.objects) objects_.push_back({o.name, o.hrdfs});
  entry.encoding = std::move(e);
  return entry;
}

void Session::add_to_log(Encoding e) {
  LogEntry entry = make_entry(std::move(e));
  entry.id = next_id_++;
  log_.push_back(std::move(entry));
  // Beyond the cap, the oldest entry that no view shows goes, with its folder.
  while (log_.size() > options_.max_log) {
    auto victim = std::find_if(log_.begin(), log_.end(), [&](const LogEntry& l) {
      return std::none_of(current_.begin(), current_.end(), [&](const auto& c) { return c.second == l.id; });
    });
    if (victim == log_.end()) break;
    std::error_code ec;
    fs::remove_all(victim->encoding.settings.output_dir, ec);
    log_.erase(victim);
  }
}

const LogEntry* Session::current(Method m) const {
  const LogEntry* logged = nullptr;
  if (const auto it = current_.find(m); it != current_.end())
    for (const LogEntry& e : log_)
      if (e.id == it->second) logged = &e;
  const auto preview = previews_.find(m);
  if (preview != previews_.end() && preview->second.encoding.generation == generation_ &&
      (logged == nullptr || logged->fingerprint != fingerprint_))
    return &preview->second;
  return logged;
}

bool Session::settled() const {
  if (due_ || !worker_->idle()) return false;
  const std::string& f = fingerprint_;
  return std::all_of(options_.methods.begin(), options_.methods.end(), [&](Method m) {
    const LogEntry* e = current(m);
    return e != nullptr && e->fingerprint == f && !e->preview;
  }) || !failures_.empty() || cancelled_;
}

bool Session::restore(std::uint64_t id, Clock::time_point now) {
  const auto it = std::find_if(log_.begin(), log_.end(), [&](const LogEntry& e) { return e.id == id; });
  if (it == log_.end()) return false;
  cook::CookSettings s = it->encoding.settings;
  s.output_dir.clear();
  const Method m = it->encoding.method;
  if (fingerprint(s) != fingerprint_) {
    undo_.push_back(settings_);
    redo_.clear();
    make_current(std::move(s), now);
  }
  current_[m] = id;
  return true;
}

std::string Session::config_json(const fs::path& config_dir) const {
  cook::CookSettings s = settings_;
  s.cache_dir.clear(); // the editor's cache is its own; a build uses its own
  return cook::cook_config_json(s, config_dir);
}

void Session::save_config(const fs::path& config_file) const {
  write_text(config_file, config_json(fs::absolute(config_file).parent_path()));
}

void Session::save_state() const { save_config(options_.work_dir / kStateFile); }

std::optional<cook::CookSettings> Session::load_state(const fs::path& work_dir, const cook::CookSettings& defaults) {
  const fs::path file = work_dir / kStateFile;
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  cook::CookSettings s = defaults;
  try {
    cook::load_cook_config(file, s);
  } catch (const cook::CookError&) {
    return std::nullopt; // a state file from another version: start from the defaults
  }
  return s;
}

} // namespace slf::editor
