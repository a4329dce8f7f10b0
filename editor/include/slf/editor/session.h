// SPDX-License-Identifier: Apache-2.0
// An editing session on one scene, with no UI and no GL: the settings being tuned (the cooker's
// own CookSettings, so what is tuned is what slf-cook cooks), their validation, undo and redo,
// the debounced background encode of each compared method (encode_worker.h), and the
// experiment log of every encoding tried. The panel (editor_panel.h) draws it; tests drive it
// directly.
//
// Threading: one thread (the editor's); the encodes run on the worker's.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slf/editor/encode_worker.h"

namespace slf::editor {

using Clock = std::chrono::steady_clock;

// Why a value cannot be applied: the setting's config key path ("clusters",
// "objects.Sphere.sparsity[0]") and what is wrong with it.
struct ParamIssue {
  std::string key;
  std::string message;
};

// The high bit marks a preview's LogEntry::id: views tell encodings apart by id, and a preview
// is never a log entry.
inline constexpr std::uint64_t kPreviewId = std::uint64_t{1} << 63;

// One encoding tried, kept for the experiment log.
struct LogEntry {
  std::uint64_t id = 0; // 1, 2, ... in finishing order
  Encoding encoding;
  std::string fingerprint;     // the settings that change its bytes, as config text
  std::size_t bytes = 0;       // asset planes, every object (Codec::byte_cost)
  std::size_t raw_bytes = 0;   // fp16 RawSlf, every object
  double psnr_eq5_y = 0.0;     // Eq. 5 of plane Y, mean over objects
  double psnr_eq5_rgb = 0.0;   // Eq. 5 of the linear RGB reconstruction, mean over objects
  double encode_seconds = 0.0; // the cook's cluster + encode time (0 where it hit the cache)
  bool preview = false;        // CEOB's preview (Encoding::preview): shown, never in the log
  double ratio() const { return bytes > 0 ? static_cast<double>(raw_bytes) / static_cast<double>(bytes) : 0.0; }
};

struct SceneObjectInfo {
  std::string name;
  std::size_t hrdfs = 0;
};

struct SessionOptions {
  std::filesystem::path scene;     // .gltf / .glb to tune
  std::filesystem::path work_dir;  // the encodings (one folder each) and the saved state
  cook::CookSettings settings;     // the starting settings (scene, output_dir and methods are the session's)
  std::vector<Method> methods{Method::ceob, Method::cpca, Method::sh}; // encoded for the views
  double debounce_seconds = 0.3;   // a change waits this long for the next before it encodes
  std::size_t max_log = 256;       // oldest entries (and their folders) go beyond it
  std::function<void(std::uint64_t, Method)> before_cook; // WorkerOptions::before_cook
  bool ceob_preview = true;        // WorkerOptions::ceob_preview
  // MiB the editor's own cache (work_dir/cache, where settings name none) keeps: every setting
  // tried leaves entries there, so the least recently used go beyond it (CookSettings::cache_limit_mb).
  std::size_t cache_limit_mb = 4096;
};

class Session {
public:
  // Starts the first encode at once (the bake, or the cache's RawSlf, then every method).
  explicit Session(SessionOptions options);
  ~Session();

  const cook::CookSettings& settings() const { return settings_; }
  const std::vector<Method>& methods() const { return options_.methods; }
  const std::filesystem::path& scene() const { return options_.scene; }
  const std::filesystem::path& work_dir() const { return options_.work_dir; }

  // The first thing wrong with `settings`, or nothing: the cooker's ranges (check_cook_values)
  // and what the scene allows (tau and k at most an object's HRDF count, t at most m1 x m2 of
  // the plane as encoded), once the first encode has measured the scene.
  std::optional<ParamIssue> validate(const cook::CookSettings& settings) const;
  // Makes `settings` current if valid (undoable) and schedules its encode after the debounce;
  // otherwise changes nothing and returns why. Equal settings are no change.
  std::optional<ParamIssue> propose(const cook::CookSettings& settings, Clock::time_point now = Clock::now());
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  bool undo(Clock::time_point now = Clock::now());
  bool redo(Clock::time_point now = Clock::now());
  // The methods the views compare; a new one is encoded with the current settings.
  void set_methods(std::vector<Method> methods, Clock::time_point now = Clock::now());

  // Once per frame: submits a change whose debounce has passed, and moves finished encodings
  // into the log. Returns true when a current encoding changed (the views must reload).
  bool tick(Clock::time_point now = Clock::now());
  // Submits a scheduled change now, skipping the rest of its debounce.
  void flush();
  // Stops the encode running (the bake too) and the one scheduled; the views keep what they
  // show. The next change encodes again.
  void cancel();
  bool cancelled() const { return cancelled_; }

  const std::vector<LogEntry>& log() const { return log_; }
  // The encoding the views show for `m`: that of the current settings once it has finished,
  // until then CEOB's preview of them once that has (LogEntry::preview), else the last one
  // shown. nullptr before the first.
  const LogEntry* current(Method m) const;
  // Whether every method's current encoding is of the current settings and nothing runs.
  bool settled() const;
  // Restores the settings of log entry `id` (undoable) and shows its encoding at once.
  bool restore(std::uint64_t id, Clock::time_point now = Clock::now());

  WorkerProgress progress() const { return worker_->progress(); }
  std::size_t dropped_results() const { return worker_->dropped(); }
  const std::vector<EncodeFailure>& failures() const { return failures_; }
  const std::vector<SceneObjectInfo>& objects() const { return objects_; }
  std::uint64_t generation() const { return generation_; }
  // What identifies the current settings' encodings: the settings that change the bytes, as
  // config text (LogEntry::fingerprint of an encoding of them). Kept, not recomputed per call.
  const std::string& settings_fingerprint() const { return fingerprint_; }
  // Encodes the cooker started for the current settings so far (0: every method came from the log).
  std::size_t encodes_submitted() const { return submitted_; }

  // The current settings as the cooker's JSON config, paths relative to `config_file`'s folder;
  // written atomically. slf-cook --config <file> cooks the same bytes.
  std::string config_json(const std::filesystem::path& config_dir) const;
  void save_config(const std::filesystem::path& config_file) const;
  // The state kept between runs (work_dir/editor-state.json: the settings as config).
  void save_state() const;
  // The settings a previous session saved in `work_dir`, if any (and valid).
  static std::optional<cook::CookSettings> load_state(const std::filesystem::path& work_dir,
                                                      const cook::CookSettings& defaults);

private:
  std::string fingerprint(const cook::CookSettings& s) const;
  void make_current(cook::CookSettings s, Clock::time_point now);
  void schedule(Clock::time_point now);
  LogEntry make_entry(Encoding e);
  void add_to_log(Encoding e);
  void drop_preview(Method m);

  SessionOptions options_;
  cook::CookSettings settings_;
  std::string fingerprint_; // fingerprint(settings_)
  std::vector<cook::CookSettings> undo_, redo_;
  std::optional<Clock::time_point> due_; // when a scheduled change encodes
  std::uint64_t generation_ = 0;
  std::size_t submitted_ = 0;
  bool cancelled_ = false;
  std::vector<LogEntry> log_;
  std::uint64_t next_id_ = 1;
  std::map<Method, std::uint64_t> current_; // method -> log id
  std::map<Method, LogEntry> previews_;     // of the current generation, until its encoding ends
  static constexpr std::size_t kRetiredPreviews = 8;
  std::deque<std::filesystem::path> retired_previews_; // dropped previews' folders, deleted later
  std::uint64_t next_preview_id_ = 1;       // previews' ids: kPreviewId | this, never a log id
  std::vector<EncodeFailure> failures_;
  std::vector<SceneObjectInfo> objects_;
  std::unique_ptr<EncodeWorker> worker_;
};

} // namespace slf::editor
