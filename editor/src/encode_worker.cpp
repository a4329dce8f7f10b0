// SPDX-License-Identifier: Apache-2.0
#include "slf/editor/encode_worker.h"

#include <algorithm>
#include <chrono>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "slf/cook/cook/cook_config.h"

namespace slf::editor {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double seconds_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

void remove_quietly(const fs::path& dir) {
  std::error_code ec;
  fs::remove_all(dir, ec); // a folder we made; failing to tidy it is not the user's problem
}

std::string message_of(const cook::CookError& e) {
  std::string m = e.file();
  if (!e.where().empty()) m += ": " + e.where();
  return m + ": " + e.what_only();
}

} // namespace

EncodeWorker::EncodeWorker(WorkerOptions options) : options_(std::move(options)) {
  thread_ = std::thread([this] { run(); });
}

EncodeWorker::~EncodeWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    pending_.reset();
  }
  wake_.notify_all();
  thread_.join();
}

void EncodeWorker::submit(std::uint64_t generation, cook::CookSettings settings, std::vector<Method> methods) {
  {
    std::lock_guard lock(mutex_);
    latest_ = std::max(latest_, generation);
    pending_ = Request{generation, std::move(settings), std::move(methods)};
    // Results of older generations still waiting to be taken are stale now.
    std::erase_if(results_, [&](const Encoding& e) {
      if (e.generation >= latest_) return false;
      remove_quietly(e.settings.output_dir);
      ++dropped_;
      return true;
    });
  }
  wake_.notify_all();
}

void EncodeWorker::cancel_before(std::uint64_t generation) {
  std::lock_guard lock(mutex_);
  if (pending_ && pending_->generation < generation) pending_.reset();
  latest_ = std::max(latest_, generation); // the running cook sees itself superseded and stops
}

bool EncodeWorker::superseded(std::uint64_t generation) const { return stop_ || generation < latest_; }

std::vector<Encoding> EncodeWorker::take_results() {
  std::lock_guard lock(mutex_);
  return std::exchange(results_, {});
}

std::vector<EncodeFailure> EncodeWorker::take_failures() {
  std::lock_guard lock(mutex_);
  return std::exchange(failures_, {});
}

WorkerProgress EncodeWorker::progress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

bool EncodeWorker::idle() const {
  std::lock_guard lock(mutex_);
  return !pending_ && !running_ && results_.empty();
}

std::size_t EncodeWorker::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

// What CEOB's annealing reads of a request: its settings without epsilon and the target mode,
// which only choose between annealed pairs (ceob.cpp's memo keeps them, keyed the same way).
// A request whose key is that of the last trained CEOB encoding re-encodes from the memo in
// a fraction of a preview's time: an error-threshold change needs no preview.
std::string EncodeWorker::annealed_key(cook::CookSettings s) const {
  s.epsilon = 0.0;
  s.target.reset();
  for (auto& [name, o] : s.objects) {
    o.epsilon.reset();
    o.target.reset();
  }
  std::erase_if(s.objects, [](const auto& entry) { return entry.second == cook::ObjectOverrides{}; }); // only epsilon or a target
  s.methods = {Method::ceob};
  return cook::cook_config_json(s, options_.work_dir, nullptr);
}

void EncodeWorker::run() {
  for (;;) {
    Request request;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || pending_.has_value(); });
      if (stop_) return;
      request = std::move(*pending_);
      pending_.reset();
      running_ = true;
    }
    // The request's methods in its order, with CEOB's preview before the first slow one; none
    // where CEOB's annealing is already in memory (annealed_key).
    std::vector<std::pair<Method, bool>> jobs;
    bool preview_due = options_.ceob_preview &&
                       std::find(request.methods.begin(), request.methods.end(), Method::ceob) != request.methods.end() &&
                       annealed_key(request.settings) != annealed_;
    for (Method m : request.methods) {
      if (preview_due && (m == Method::ceob || m == Method::ksvd)) {
        jobs.emplace_back(Method::ceob, true);
        preview_due = false;
      }
      jobs.emplace_back(m, false);
    }
    for (const auto& [m, preview] : jobs) {
      {
        std::lock_guard lock(mutex_);
        if (superseded(request.generation)) break;
      }
      cook_one(request, m, preview);
    }
    std::lock_guard lock(mutex_);
    running_ = false;
    progress_.busy = false;
  }
}

void EncodeWorker::cook_one(const Request& request, Method method, bool preview) {
  if (options_.before_cook && !preview) options_.before_cook(request.generation, method);
  Encoding e;
  e.generation = request.generation;
  e.method = method;
  e.preview = preview;
  e.settings = request.settings;
  e.settings.methods = {method};
  e.settings.ceob_preview = preview;
  e.settings.output_dir = options_.work_dir / fmt::format("{:06}-{}{}", request.generation, method_traits(method).name,
                                                          preview ? "-preview" : "");
  remove_quietly(e.settings.output_dir);

  auto stage_start = Clock::now();
  {
    std::lock_guard lock(mutex_);
    progress_ = WorkerProgress{};
    progress_.busy = true;
    progress_.generation = request.generation;
    progress_.method = method;
    progress_.preview = preview;
  }
  const cook::Progress progress = [&](const cook::ProgressInfo& p) {
    const auto now = Clock::now();
    std::lock_guard lock(mutex_);
    if (p.stage != progress_.stage) stage_start = now;
    progress_.stage = p.stage;
    progress_.item = p.item;
    progress_.done = p.done;
    progress_.total = p.total;
    progress_.stage_seconds = seconds_between(stage_start, now);
    progress_.eta_seconds = p.done > 0 && p.total >= p.done
                                ? progress_.stage_seconds * static_cast<double>(p.total - p.done) / static_cast<double>(p.done)
                                : -1.0;
    return !superseded(request.generation);
  };

  const auto start = Clock::now();
  std::optional<EncodeFailure> failure;
  try {
    e.report = cook::cook_scene(e.settings, progress);
  } catch (const cook::Cancelled&) {
    remove_quietly(e.settings.output_dir);
    std::lock_guard lock(mutex_);
    ++dropped_;
    return;
  } catch (const cook::CookError& err) {
    failure = EncodeFailure{request.generation, method, message_of(err)};
  } catch (const std::exception& err) { // the cooker's own bugs: shown, never fatal to the editor
    failure = EncodeFailure{request.generation, method, fmt::format("internal error: {}", err.what())};
  }
  e.seconds = seconds_between(start, Clock::now());
  std::lock_guard lock(mutex_);
  if (failure) {
    remove_quietly(e.settings.output_dir);
    if (!superseded(request.generation)) failures_.push_back(std::move(*failure));
    return;
  }
  if (superseded(request.generation)) {
    remove_quietly(e.settings.output_dir);
    ++dropped_;
    return;
  }
  // Only a cook that annealed fills the memo: an encoding from the disk cache leaves it as it was.
  if (method == Method::ceob && !preview) {
    bool annealed = true;
    for (const cook::CookObjectReport& o : e.report.objects)
      for (const auto& enc : o.encodings) annealed &= !enc.cache_hit;
    annealed_ = annealed ? annealed_key(request.settings) : std::string();
  }
  for (const fs::path& out : e.report.outputs) {
    const std::string ext = out.extension().string();
    if (ext == ".slf") e.slf = out;
    if (ext == ".gltf" || ext == ".glb") e.gltf = out;
  }
  results_.push_back(std::move(e));
}

} // namespace slf::editor
