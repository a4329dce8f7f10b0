// SPDX-License-Identifier: Apache-2.0
#include "slf/tool/tool.h"

#include <atomic>
#include <csignal>
#include <cstdio>

#include <fmt/format.h>

namespace slf::tools {
namespace {

std::atomic<bool> g_cancel{false};

extern "C" void on_cancel_signal(int) { g_cancel.store(true); }

} // namespace

int fail(std::string_view tool, ExitCode code, std::string_view what) {
  fmt::print(stderr, "{}: error: {}\n", tool, what);
  return static_cast<int>(code);
}

void warn(std::string_view tool, std::string_view what) { fmt::print(stderr, "{}: warning: {}\n", tool, what); }

void install_cancel_handler() {
  std::signal(SIGINT, on_cancel_signal);
  std::signal(SIGTERM, on_cancel_signal);
  report_write_limits_as_errors();
}

void report_write_limits_as_errors() {
  // Past a file-size limit (ulimit -f, a quota'd build sandbox) the kernel kills the process
  // with SIGXFSZ unless it is ignored; ignored, the write fails with EFBIG and the tool reports
  // it like a full disk: an I/O error naming the file, previous outputs intact.
  std::signal(SIGXFSZ, SIG_IGN);
}

bool cancel_requested() { return g_cancel.load(); }

} // namespace slf::tools
