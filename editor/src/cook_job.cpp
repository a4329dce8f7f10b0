// SPDX-License-Identifier: Apache-2.0
#include "slf/editor/cook_job.h"

#include <fmt/format.h>

namespace slf::editor {

CookJob::~CookJob() {
  cancel();
  wait();
}

bool CookJob::start(cook::CookSettings settings) {
  std::lock_guard guard(mutex_);
  if (status_.running) return false;
  if (thread_.joinable()) thread_.join(); // the previous one has finished
  status_ = CookJobStatus{};
  status_.running = true;
  cancel_ = false;
  thread_ = std::thread([this, s = std::move(settings)] {
    std::string message;
    bool ok = false;
    try {
      const cook::CookReport r = cook::cook_scene(s, [&](const cook::ProgressInfo& p) {
        std::lock_guard lock(mutex_);
        status_.stage = p.stage;
        status_.done = p.done;
        status_.total = p.total;
        return !cancel_;
      });
      ok = true;
      message = fmt::format("cooked {} into {} ({} files, {:.1f} s)", s.scene.filename().string(), s.output_dir.string(), r.outputs.size(), r.total_seconds);
    } catch (const cook::Cancelled&) {
      message = "cancelled: nothing was written";
    } catch (const cook::CookError& e) {
      message = e.what();
    } catch (const std::exception& e) {
      message = fmt::format("internal error: {}", e.what());
    }
    std::lock_guard lock(mutex_);
    status_.running = false;
    status_.ok = ok;
    status_.message = message;
  });
  return true;
}

void CookJob::cancel() {
  std::lock_guard lock(mutex_);
  cancel_ = true;
}

CookJobStatus CookJob::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void CookJob::wait() {
  if (thread_.joinable()) thread_.join();
}

} // namespace slf::editor
