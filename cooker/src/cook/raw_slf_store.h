// SPDX-License-Identifier: Apache-2.0
// Where a cook keeps its objects' RawSlf between its stages (internal to the cook). The stages
// run over every object in turn (bake, cluster, encode), and a scene's RawSlf is its largest
// data: 4 bytes per value, 406 MB for the 66 264 HRDFs of content/silver_glossy at 32 x 16,
// several GB at hundreds of thousands of HRDFs. So each object's RawSlf stays in memory only
// while the resident ones fit the cook's memory budget (CookSettings::memory_budget_mb);
// the others live on disk, in the object's cache entry when the cook has a cache, else in a
// spill file, and are read back for each use and freed after it. A cook then needs about the
// budget plus its largest object, whatever the scene's size (docs/cook.md, "Memory").
//
// Spill files go to a folder inside the output folder (where the outputs will be written, so
// on a disk with room for them; a system temporary folder is often in memory), removed with
// the store, also when the cook fails or is cancelled.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include "slf/cook/bake/raw_slf_cache.h"
#include "slf/core/raw_slf.h"

namespace slf::cook::detail {

class RawSlfStore {
public:
  // `cache_dir` may be empty (no cache: objects over the budget are spilled under
  // `spill_parent`); `budget` in bytes (0: every object streams from disk).
  RawSlfStore(std::filesystem::path cache_dir, std::filesystem::path spill_parent, std::size_t budget);
  ~RawSlfStore();
  RawSlfStore(const RawSlfStore&) = delete;
  RawSlfStore& operator=(const RawSlfStore&) = delete;

  // Keeps object `object`'s RawSlf. `in_cache`: the cache entry under `key` holds exactly it
  // (it was just loaded from there, or stored), so it need not be written again. Throws
  // std::runtime_error naming the file when a spill file cannot be written.
  void put(std::size_t object, const RawSlfCacheKey& key, RawSlf raw, bool in_cache);

  // The object's RawSlf: the resident one, or read back from disk, freed when the last copy of
  // the pointer goes (keep it for as long as the work on the object lasts). Throws
  // std::runtime_error saying why when its file (file_of) cannot be read back (deleted or
  // damaged since), std::logic_error for an object never put.
  std::shared_ptr<const RawSlf> get(std::size_t object) const;
  // Where an object on disk is (empty for one in memory).
  const std::filesystem::path& file_of(std::size_t object) const { return entries_.at(object).file; }

  // The bytes of the resident RawSlfs; how many objects are on disk; how many reads back there were.
  std::size_t resident_bytes() const { return resident_bytes_; }
  std::size_t on_disk() const;
  std::size_t reads() const { return reads_; }

  // A RawSlf's values in memory.
  static std::size_t bytes_of(const RawSlf& raw);

private:
  struct Entry {
    std::shared_ptr<const RawSlf> resident; // null: on disk, at `file`
    std::filesystem::path file;
  };
  std::filesystem::path cache_dir_, spill_parent_, spill_dir_;
  std::vector<std::filesystem::path> created_; // folders above the spill folder that it created, deepest first
  std::size_t budget_ = 0, resident_bytes_ = 0;
  mutable std::size_t reads_ = 0;
  std::vector<Entry> entries_; // by object
};

} // namespace slf::cook::detail
