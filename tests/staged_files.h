// SPDX-License-Identifier: Apache-2.0
// What the atomic write path (cooker/include/slf/cook/write/staged_file.h) may leave behind:
// nothing but its targets. Its temporaries are named ".<target>.tmp-XXXXXX" beside them.
#pragma once

#include <filesystem>
#include <string>

namespace slf::testing {

// Whether `dir` holds a temporary of a staged write (a failed or interrupted one left it).
inline bool holds_staged_temporaries(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

} // namespace slf::testing
