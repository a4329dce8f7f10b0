// SPDX-License-Identifier: Apache-2.0
// Progress of long stages on stderr, shared by the command-line tools (tool.h). On a terminal one line
// per stage is redrawn in place (at most 10 times a second): a bar, done/total, elapsed time,
// an ETA and the item being worked on. Otherwise (logs, CI) plain lines: the start, every
// 10 %, and the end of each stage, so a log stays short and still shows that work moves.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

#include <fmt/format.h>
#include <unistd.h>

namespace slf::tools {

class StageProgress {
public:
  explicit StageProgress(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {}
  ~StageProgress() {
    if (open_line_) std::fputc('\n', stderr);
  }
  StageProgress(const StageProgress&) = delete;
  StageProgress& operator=(const StageProgress&) = delete;

  // `stage` names the work ("bake"); a new name, `done` going back, or a restart() starts a
  // new line and a new clock. A finished stage reports its end once.
  void update(const std::string& stage, const std::string& item, std::size_t done, std::size_t total) {
    if (quiet_) return;
    const Clock::time_point now = Clock::now();
    const bool again = stage == stage_ && (done < last_done_ || total != last_total_ || restart_);
    restart_ = false;
    last_done_ = done;
    last_total_ = total;
    if (stage != stage_ || again) {
      if (open_line_) std::fputc('\n', stderr);
      open_line_ = false;
      stage_ = stage;
      start_ = now;
      last_draw_ = Clock::time_point{};
      next_decile_ = 0;
      finished_ = false;
    }
    const bool finished = done >= total;
    if (finished && finished_) return; // a stage reports its end once
    finished_ = finished;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double fraction = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
    if (tty_) {
      if (!finished && now - last_draw_ < std::chrono::milliseconds(100)) return;
      last_draw_ = now;
      constexpr int kWidth = 24;
      const int filled = static_cast<int>(fraction * kWidth);
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(kWidth, '-');
      fmt::print(stderr, "\r\033[K{:<8} [{}] {:3.0f}% {}/{} {} {}", stage, bar, 100.0 * fraction, done, total,
                 timing(elapsed, fraction, finished), item);
      open_line_ = !finished;
      if (finished) std::fputc('\n', stderr);
    } else {
      const int decile = static_cast<int>(fraction * 10.0);
      if (!finished && done != 0 && decile < next_decile_) return;
      if (!finished && done == 0 && next_decile_ > 0) return;
      next_decile_ = decile + 1;
      fmt::print(stderr, "{}: {}/{} ({:.0f}%) {}{}{}\n", stage, done, total, 100.0 * fraction,
                 timing(elapsed, fraction, finished), item.empty() ? "" : " ", item);
    }
  }

  // The next update starts its stage afresh, even under the same name (the same stage run again).
  void restart() { restart_ = true; }

private:
  using Clock = std::chrono::steady_clock;

  static std::string duration(double s) {
    if (s < 60.0) return fmt::format("{:.1f} s", s);
    const int total = static_cast<int>(s + 0.5);
    return total < 3600 ? fmt::format("{}m{:02}s", total / 60, total % 60)
                        : fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
  }
  static std::string timing(double elapsed, double fraction, bool finished) {
    if (finished) return "in " + duration(elapsed);
    if (fraction <= 0.0) return duration(elapsed) + ", ETA --";
    return duration(elapsed) + ", ETA " + duration(elapsed * (1.0 - fraction) / fraction);
  }

  bool quiet_;
  bool tty_;
  bool open_line_ = false;
  bool finished_ = false;
  bool restart_ = false;
  std::string stage_;
  Clock::time_point start_{};
  Clock::time_point last_draw_{};
  int next_decile_ = 0;
  std::size_t last_done_ = 0;
  std::size_t last_total_ = 0;
};

} // namespace slf::tools
