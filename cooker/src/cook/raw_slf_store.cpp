// SPDX-License-Identifier: Apache-2.0
#include "raw_slf_store.h"

#include "slf/cook/common/cache_folder.h"

#include <random>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <fmt/format.h>

namespace slf::cook::detail {

namespace fs = std::filesystem;

RawSlfStore::RawSlfStore(fs::path cache_dir, fs::path spill_parent, std::size_t budget)
    : cache_dir_(std::move(cache_dir)), spill_parent_(std::move(spill_parent)), budget_(budget) {}

RawSlfStore::~RawSlfStore() {
  std::error_code ec; // a destructor: a folder that cannot be removed stays, named nowhere else
  if (!spill_dir_.empty()) fs::remove_all(spill_dir_, ec);
  // The folders made only to hold the spill folder go too, deepest first (a cook that failed
  // before writing leaves no trace); one with anything else in it stays, and so do its parents.
  for (const fs::path& made : created_)
    if (!fs::is_empty(made, ec) || !fs::remove(made, ec)) break;
}

std::size_t RawSlfStore::bytes_of(const RawSlf& raw) {
  std::size_t bytes = 0;
  for (const HrdfPlane& p : raw.planes) bytes += p.values.size() * sizeof(float);
  return bytes;
}

void RawSlfStore::put(std::size_t object, const RawSlfCacheKey& key, RawSlf raw, bool in_cache) {
  if (entries_.size() <= object) entries_.resize(object + 1);
  Entry& e = entries_[object];
  const std::size_t bytes = bytes_of(raw);
  if (resident_bytes_ + bytes <= budget_) {
    resident_bytes_ += bytes;
    e.resident = std::make_shared<const RawSlf>(std::move(raw));
    return;
  }
  if (in_cache) {
    e.file = raw_slf_cache_path(cache_dir_, key);
    return;
  }
  if (spill_dir_.empty()) {
    // A name of its own, so that two cooks into one folder never share spill files.
    std::random_device entropy;
    const fs::path dir = spill_parent_ / fmt::format(".slf-cook-spill-{:08x}{:08x}", entropy(), entropy());
    std::error_code ec;
    for (fs::path p = fs::absolute(spill_parent_, ec); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
      created_.push_back(p); // deepest first
      if (p == p.parent_path()) break;
    }
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error(fmt::format("{}: cannot create the spill folder: {}", dir.string(), ec.message()));
    spill_dir_ = dir;
  }
  store_raw_slf(spill_dir_, key, raw); // names the file when it cannot be written
  e.file = raw_slf_cache_path(spill_dir_, key);
}

std::shared_ptr<const RawSlf> RawSlfStore::get(std::size_t object) const {
  if (object >= entries_.size() || (!entries_[object].resident && entries_[object].file.empty()))
    throw std::logic_error(fmt::format("RawSlfStore: object {} was never stored", object));
  const Entry& e = entries_[object];
  if (e.resident) return e.resident;
  RawSlfCacheLoad load = load_raw_slf_file(e.file);
  if (!load.slf)
    throw std::runtime_error(fmt::format("reading the object's baked data back failed: {} (changed or deleted during the cook?)",
                                         load.miss_reason));
  // A cache entry read back is in use: pruning by a concurrent cook spares recently used entries.
  if (e.file.parent_path() != spill_dir_) mark_cache_entry_used(e.file);
  ++reads_;
  return std::make_shared<const RawSlf>(std::move(*load.slf));
}

std::size_t RawSlfStore::on_disk() const {
  std::size_t count = 0;
  for (const Entry& e : entries_) count += !e.resident && !e.file.empty();
  return count;
}

} // namespace slf::cook::detail
