// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/common/cache_folder.h"

#include <algorithm>
#include <array>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>

namespace slf::cook {

namespace fs = std::filesystem;

bool is_cache_entry(const fs::path& file) {
  static constexpr std::array<std::string_view, 4> kSuffixes{".rawslf", ".enc.slf", ".clusters", ".anneal"};
  static constexpr std::size_t kKeyDigits = 32; // every cache names its entries by a 128-bit key in hex
  const std::string name = file.filename().string();
  if (name.size() <= kKeyDigits || !std::all_of(name.begin(), name.begin() + kKeyDigits, [](char c) {
        return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
      }))
    return false;
  const std::string_view suffix = std::string_view(name).substr(kKeyDigits);
  return std::find(kSuffixes.begin(), kSuffixes.end(), suffix) != kSuffixes.end();
}

void mark_cache_entry_used(const fs::path& entry) noexcept {
  // utimensat with no times sets "now", which needs only write permission on the file; an
  // explicit time (std::filesystem::last_write_time) needs its ownership, which a cache shared
  // by a team does not give.
  ::utimensat(AT_FDCWD, entry.c_str(), nullptr, 0);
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
  std::error_code walk; // the listing's own: an entry that vanishes meanwhile must not end it
  for (const fs::directory_iterator end; it != end; it.increment(walk)) {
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
  if (walk) report.failures.push_back(dir.string() + ": " + walk.message()); // the listing stopped there
  if (report.bytes <= limit_bytes) return report;
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.used != b.used ? a.used < b.used : a.path.filename() < b.path.filename();
  });
  for (const Entry& e : entries) {
    if (report.bytes_after() <= limit_bytes) break;
    if (e.used >= in_use_since) continue;
    // Used since the listing (a concurrent cook marks what it reads back): spared.
    if (const fs::file_time_type now_used = fs::last_write_time(e.path, ec); !ec && now_used >= in_use_since) continue;
    const bool removed = fs::remove(e.path, ec);
    if (ec) {
      report.failures.push_back(e.path.string() + ": cannot remove: " + ec.message());
      continue;
    }
    if (!removed) { // gone already (another cook's pruning): no longer in the folder either
      report.bytes -= e.bytes;
      --report.entries;
      continue;
    }
    ++report.removed_entries;
    report.removed_bytes += e.bytes;
  }
  return report;
}

} // namespace slf::cook
