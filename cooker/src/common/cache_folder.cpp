// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/common/cache_folder.h"

#include <algorithm>
#include <array>
#include <string_view>
#include <system_error>

namespace slf::cook {

namespace fs = std::filesystem;

bool is_cache_entry(const fs::path& file) {
  static constexpr std::array<std::string_view, 4> kSuffixes{".rawslf", ".enc.slf", ".clusters", ".anneal"};
  const std::string name = file.filename().string();
  return std::any_of(kSuffixes.begin(), kSuffixes.end(), [&](std::string_view s) {
    return name.size() > s.size() && std::string_view(name).substr(name.size() - s.size()) == s;
  });
}

void mark_cache_entry_used(const fs::path& entry) noexcept {
  std::error_code ec;
  fs::last_write_time(entry, fs::file_time_type::clock::now(), ec);
}

CachePruneReport prune_cache(const fs::path& dir, std::uint64_t limit_bytes, fs::file_time_type in_use_since) {
  CachePruneReport report;
  struct Entry {
    fs::path path;
    std::uint64_t bytes;
    fs::file_time_type used;
  };
  std::vector<Entry> entries;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) {
    if (ec != std::errc::no_such_file_or_directory) report.failures.push_back(dir.string() + ": " + ec.message());
    return report;
  }
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec) {
      report.failures.push_back(dir.string() + ": " + ec.message());
      break;
    }
    const fs::path path = it->path();
    if (!is_cache_entry(path) || !it->is_regular_file(ec) || ec) continue;
    const std::uintmax_t bytes = it->file_size(ec);
    if (ec) continue; // removed meanwhile (another cook pruning): not ours to count
    const fs::file_time_type used = fs::last_write_time(path, ec);
    if (ec) continue;
    entries.push_back({path, bytes, used});
    ++report.entries;
    report.bytes += bytes;
    if (used >= in_use_since) report.in_use_bytes += bytes;
  }
  if (report.bytes <= limit_bytes) return report;
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.used != b.used ? a.used < b.used : a.path.filename() < b.path.filename();
  });
  for (const Entry& e : entries) {
    if (report.bytes_after() <= limit_bytes) break;
    if (e.used >= in_use_since) continue;
    if (!fs::remove(e.path, ec) || ec) {
      if (ec) report.failures.push_back(e.path.string() + ": cannot remove: " + ec.message());
      continue;
    }
    ++report.removed_entries;
    report.removed_bytes += e.bytes;
  }
  return report;
}

} // namespace slf::cook
