// SPDX-License-Identifier: Apache-2.0
// The editor's background encoder: one thread that cooks the scene with the cooker library
// (cook_scene, through the RawSlf cache) once per method of a request, each into a folder of
// its own, so what the editor shows is byte for byte what slf-cook writes for the same settings.
// A newer request supersedes the running one: its cook is cancelled through the Progress
// callback, and any result of an older generation is dropped, never shown.
//
// Threading: every member on one thread (the editor's); the work runs on the internal thread,
// joined by the destructor.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "slf/cook/cook/cook.h"

namespace slf::editor {

// One cooked encoding: the scene cooked with one method.
struct Encoding {
  std::uint64_t generation = 0;
  Method method = Method::ceob;
  // CEOB's preview: its exemplar pairs as training starts them, not annealed
  // (CookSettings::ceob_preview), shown while the trained encoding of the same settings runs.
  bool preview = false;
  cook::CookSettings settings;  // as cooked (methods = {method}, output_dir = its folder)
  std::filesystem::path gltf;   // the cooked scene referencing the asset
  std::filesystem::path slf;    // the asset
  cook::CookReport report;
  double seconds = 0.0;         // wall time of the cook
};

struct EncodeFailure {
  std::uint64_t generation = 0;
  Method method = Method::ceob;
  std::string message;          // "<file>: <where>: <what>", as slf-cook prints it
};

// What the worker is doing now, for a progress bar.
struct WorkerProgress {
  bool busy = false;
  std::uint64_t generation = 0;
  Method method = Method::ceob;
  bool preview = false;         // CEOB's preview (Encoding::preview)
  std::string stage, item;      // the cook's stage ("bake", "encode", ...) and its item
  std::size_t done = 0, total = 0;
  double stage_seconds = 0.0;   // in this stage so far
  double eta_seconds = -1.0;    // of this stage, from its rate so far; -1 unknown
};

struct WorkerOptions {
  std::filesystem::path work_dir; // receives one folder per encoding: <generation>-<method>
  // Called on the worker thread before each cook, with its generation and method (tests hold
  // the worker here to make a result stale on purpose).
  std::function<void(std::uint64_t generation, Method method)> before_cook;
  // Before CEOB's cook (and K-SVD's, the other slow one), a CEOB preview (Encoding::preview):
  // annealing is nearly all of CEOB's time, so the preview is on screen in about what CPCA
  // takes, seconds before the trained pairs.
  bool ceob_preview = true;
};

class EncodeWorker {
public:
  explicit EncodeWorker(WorkerOptions options);
  ~EncodeWorker();
  EncodeWorker(const EncodeWorker&) = delete;
  EncodeWorker& operator=(const EncodeWorker&) = delete;

  // Cooks `settings` once per method in `methods`, in that order, as generation `generation`
  // (increasing from call to call). Replaces a request not started yet and cancels the
  // running one.
  void submit(std::uint64_t generation, cook::CookSettings settings, std::vector<Method> methods);
  // Cancels the running cook and forgets the pending request if they are older than
  // `generation` (what a change does before its debounce has passed).
  void cancel_before(std::uint64_t generation);
  // Encodings of the latest generation finished since the last call, in finishing order.
  std::vector<Encoding> take_results();
  std::vector<EncodeFailure> take_failures();
  WorkerProgress progress() const;
  bool idle() const; // nothing pending, nothing running, nothing untaken
  // Results of superseded generations that were dropped (their folders removed), so far.
  std::size_t dropped() const;

private:
  struct Request {
    std::uint64_t generation = 0;
    cook::CookSettings settings;
    std::vector<Method> methods;
  };
  void run();
  void cook_one(const Request& request, Method method, bool preview);
  bool superseded(std::uint64_t generation) const; // callers hold mutex_
  std::string annealed_key(cook::CookSettings settings) const;

  WorkerOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Request> pending_;
  std::string annealed_; // the worker thread's: annealed_key of the last trained CEOB encoding
  std::uint64_t latest_ = 0; // the newest generation submitted
  bool running_ = false, stop_ = false;
  WorkerProgress progress_;
  std::vector<Encoding> results_;
  std::vector<EncodeFailure> failures_;
  std::size_t dropped_ = 0;
  std::thread thread_;
};

} // namespace slf::editor
