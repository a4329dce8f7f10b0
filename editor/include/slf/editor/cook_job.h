// SPDX-License-Identifier: Apache-2.0
// The editor's Cook button: cook_scene with the editor's settings into a folder the user
// chose, on a thread of its own, with progress and cancel. The result is what
// `slf-cook --config <saved config>` writes.
#pragma once

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "slf/cook/cook/cook.h"

namespace slf::editor {

struct CookJobStatus {
  bool running = false;
  std::string stage;
  std::size_t done = 0, total = 0;
  std::optional<std::string> message; // when finished: what was written, or why it failed
  bool ok = false;
};

class CookJob {
public:
  CookJob() = default;
  ~CookJob(); // cancels and joins
  CookJob(const CookJob&) = delete;
  CookJob& operator=(const CookJob&) = delete;
  // Starts the cook unless one runs (then returns false).
  bool start(cook::CookSettings settings);
  void cancel();
  CookJobStatus status() const;
  void wait(); // until it finishes (tests, scripts)

private:
  mutable std::mutex mutex_;
  CookJobStatus status_;
  bool cancel_ = false;
  std::thread thread_;
};

} // namespace slf::editor
