// SPDX-License-Identifier: Apache-2.0
// The cache folder (slf-cook --cache, the editor's): which files are its entries, marking an
// entry used, and keeping the folder within a size by removing the least recently used entries
// (slf-cook --cache-limit; docs/cook.md, "Caches and incremental cooks"). Every cache writes its
// entries atomically, so an entry's modification time is when it was written; a hit marks it
// used again, so the oldest times are the entries no cook has needed for longest.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace slf::cook {

// A cache entry, by its name: <key>.rawslf, <key>.enc.slf, <key>.clusters or <key>.anneal, the
// key 32 lowercase hex digits. Pruning never touches anything else in the folder (a staging file
// being written, or a user's own file in a folder they also gave as the cache).
bool is_cache_entry(const std::filesystem::path& file);

// Sets the entry's modification time to now (which needs write permission on it, not ownership).
// Best effort: where it cannot (a read-only cache), the entry keeps its time and may be pruned
// sooner than its use deserves.
void mark_cache_entry_used(const std::filesystem::path& entry) noexcept;

struct CachePruneReport {
  std::uint64_t entries = 0, bytes = 0;                 // in the folder, before
  std::uint64_t removed_entries = 0, removed_bytes = 0; // least recently used first
  std::uint64_t in_use_bytes = 0;                       // entries used since `in_use_since` (never removed)
  std::vector<std::string> failures;                    // "<file>: <why>", for the cook's warnings
  std::uint64_t bytes_after() const { return bytes - removed_bytes; }
};

// Removes the least recently used entries of `dir` (oldest modification time first, ties by
// name) until the entries total at most `limit_bytes`, never one used since `in_use_since` (the
// current cook's: it may be over the limit alone, which the report shows). A folder that does
// not exist is empty. Never throws for the folder's contents: what cannot be read or removed is
// skipped and listed in `failures`.
CachePruneReport prune_cache(const std::filesystem::path& dir, std::uint64_t limit_bytes,
                             std::filesystem::file_time_type in_use_since);

} // namespace slf::cook
