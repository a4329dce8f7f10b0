// SPDX-License-Identifier: Apache-2.0
// The scaffold every slfkit command-line tool shares (STYLE.md 13, after KTX-Software's
// tools/ktx/command.h): one exit-code type, one way to report an error or a warning, and one
// cancellation path for Ctrl-C. Progress goes through StageProgress (stage_progress.h); files
// are written through the cooker's one atomic write path (write/staged_file.h).
#pragma once

#include <string_view>

namespace slf::tools {

// The documented exit codes of every tool (README, docs/cook.md). The cooker's CookErrorKind
// uses the same numbers for the same kinds.
enum class ExitCode : int {
  success = 0,
  invalid_input = 1,     // a scene, asset or data file is bad (the file is named)
  invalid_arguments = 2, // a flag or config value is bad (the flag or key is named)
  io = 3,                // a file could not be read or written
  internal = 4,          // a bug: please report it
  target_not_met = 5,    // slf-cook --require-target: everything was written, but a target was not met
  cancelled = 130,       // Ctrl-C or SIGTERM; nothing was written
};

// Prints "<tool>: error: <what>" to stderr and returns `code` for main to return.
int fail(std::string_view tool, ExitCode code, std::string_view what);
// Prints "<tool>: warning: <what>" to stderr.
void warn(std::string_view tool, std::string_view what);

// Installs handlers for SIGINT and SIGTERM that only set a flag (async-signal-safe); long work
// polls cancel_requested() from its Progress callback and stops cleanly. Also calls
// report_write_limits_as_errors(). Idempotent.
void install_cancel_handler();
// Ignores SIGXFSZ, so a file-size limit fails the write (an I/O error the tool reports, like a
// full disk) instead of killing the tool. Every tool that writes files calls it (slf-view, which
// handles its window's own events, calls only this). Idempotent.
void report_write_limits_as_errors();
bool cancel_requested();

} // namespace slf::tools
