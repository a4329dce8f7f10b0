// SPDX-License-Identifier: Apache-2.0
// The cache folder's upkeep: which files are entries, marking one used, and pruning the least
// recently used down to a limit without touching this cook's entries or anything that is not an
// entry.
#include "slf/cook/common/cache_folder.h"

#include <chrono>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "cooker/import/gltf_test_util.h"

namespace slf::cook {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class CacheFolder : public testing::TempDirTest {
protected:
  // A file of `bytes` bytes whose modification time is `age` ago.
  fs::path file(const std::string& name, std::size_t bytes, fs::file_time_type::duration age) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << std::string(bytes, 'x');
    fs::last_write_time(p, now_ - age);
    return p;
  }
  const fs::file_time_type now_ = fs::file_time_type::clock::now();
};

TEST(CacheEntry, IsAHexKeyAndASuffix) {
  const std::string key = "0123456789abcdef0123456789abcdef";
  for (const std::string& name : {key + ".rawslf", key + ".enc.slf", key + ".clusters", key + ".anneal", "/a/b/" + key + ".rawslf"})
    EXPECT_TRUE(is_cache_entry(name)) << name;
  // A user's files in a folder they also gave as the cache, staging files, other keys' shapes.
  for (const std::string& name : {std::string("scene.slf"), std::string("foo.enc.slf"), std::string("x.rawslf"),
                                  key + ".slf", key + ".rawslf.tmp-1234", "." + key + ".rawslf.tmp-1234", key + ".anneal~",
                                  key.substr(1) + ".rawslf", std::string("0123456789ABCDEF0123456789ABCDEF.rawslf"), key + "0.rawslf"})
    EXPECT_FALSE(is_cache_entry(name)) << name;
}

TEST_F(CacheFolder, MarkingAnEntryUsedMakesItNew) {
  const fs::path p = file("0000000000000000000000000000000a.rawslf", 10, 48h);
  mark_cache_entry_used(p);
  EXPECT_GE(fs::last_write_time(p), now_ - 1min);
  mark_cache_entry_used(dir_ / "0000000000000000000000000000000f.rawslf"); // best effort: no throw, nothing created
  EXPECT_FALSE(fs::exists(dir_ / "0000000000000000000000000000000f.rawslf"));
}

TEST_F(CacheFolder, RemovesTheLeastRecentlyUsedEntriesDownToTheLimit) {
  const fs::path oldest = file("00000000000000000000000000000001.rawslf", 400, 72h);
  const fs::path older = file("00000000000000000000000000000002.enc.slf", 300, 48h);
  const fs::path old = file("00000000000000000000000000000003.clusters", 200, 24h);
  const fs::path recent = file("00000000000000000000000000000004.anneal", 100, 2h);
  const fs::path foreign = file("notes.txt", 5000, 100h); // not an entry: never counted or removed
  const CachePruneReport r = prune_cache(dir_, 350, now_ - 1h);
  EXPECT_EQ(r.entries, 4u);
  EXPECT_EQ(r.bytes, 1000u);
  EXPECT_EQ(r.removed_entries, 2u); // 1000 -> 600 -> 300
  EXPECT_EQ(r.removed_bytes, 700u);
  EXPECT_EQ(r.bytes_after(), 300u);
  EXPECT_TRUE(r.failures.empty());
  EXPECT_FALSE(fs::exists(oldest));
  EXPECT_FALSE(fs::exists(older));
  EXPECT_TRUE(fs::exists(old));
  EXPECT_TRUE(fs::exists(recent));
  EXPECT_TRUE(fs::exists(foreign));
}

TEST_F(CacheFolder, NeverRemovesEntriesInUseEvenOverTheLimit) {
  const fs::path in_use = file("0000000000000000000000000000000a.rawslf", 800, 10s);
  const fs::path stale = file("0000000000000000000000000000000b.rawslf", 100, 30 * 24h);
  const CachePruneReport r = prune_cache(dir_, 500, now_ - 1h);
  EXPECT_EQ(r.in_use_bytes, 800u);
  EXPECT_EQ(r.removed_entries, 1u);
  EXPECT_EQ(r.bytes_after(), 800u); // over the limit: the caller warns
  EXPECT_TRUE(fs::exists(in_use));
  EXPECT_FALSE(fs::exists(stale));
}

TEST_F(CacheFolder, WithinTheLimitNothingIsRemoved) {
  file("0000000000000000000000000000000a.rawslf", 100, 100h);
  file("0000000000000000000000000000000b.anneal", 100, 200h);
  const CachePruneReport r = prune_cache(dir_, 200, now_);
  EXPECT_EQ(r.removed_entries, 0u);
  EXPECT_EQ(r.bytes_after(), 200u);
  EXPECT_TRUE(fs::exists(dir_ / "0000000000000000000000000000000a.rawslf"));
  EXPECT_TRUE(fs::exists(dir_ / "0000000000000000000000000000000b.anneal"));
}

TEST_F(CacheFolder, ATieInAgeGoesByName) {
  file("0000000000000000000000000000000b.rawslf", 100, 5h);
  file("0000000000000000000000000000000a.rawslf", 100, 5h);
  const CachePruneReport r = prune_cache(dir_, 100, now_);
  EXPECT_EQ(r.removed_entries, 1u);
  EXPECT_FALSE(fs::exists(dir_ / "0000000000000000000000000000000a.rawslf"));
  EXPECT_TRUE(fs::exists(dir_ / "0000000000000000000000000000000b.rawslf"));
}

TEST_F(CacheFolder, AMissingFolderIsEmptyAndSubfoldersAreNotEntries) {
  const CachePruneReport none = prune_cache(dir_ / "absent", 0, now_);
  EXPECT_EQ(none.entries, 0u);
  EXPECT_TRUE(none.failures.empty());
  fs::create_directories(dir_ / "0000000000000000000000000000000e.rawslf");
  const CachePruneReport r = prune_cache(dir_, 0, now_);
  EXPECT_EQ(r.entries, 0u);
  EXPECT_TRUE(fs::is_directory(dir_ / "0000000000000000000000000000000e.rawslf"));
}

} // namespace
} // namespace slf::cook
