// SPDX-License-Identifier: Apache-2.0
// CEOB's annealed pairs on disk (ceob_anneal_file.h, CeobMemoUse): an entry read
// back by a later "process" (the memory memo cleared) gives exactly what annealing afresh gives,
// trace included; a damaged or truncated entry is a miss that anneals again and rewrites it; a
// folder that cannot be written is counted, never an encoding error.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <iterator>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "cooker/test_data.h"
#include "slf/cook/encode/codecs/ceob.h"

namespace slf::cook {
namespace {

namespace fs = std::filesystem;
using testing::as_set;
using testing::lobe_plane;

class CeobAnnealFile : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("slf_anneal_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    use_ = std::make_shared<CeobMemoUse>(dir_);
    clear_ceob_memo();
  }
  void TearDown() override {
    clear_ceob_memo();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::vector<fs::path> entries() const {
    std::vector<fs::path> out;
    if (fs::exists(dir_))
      for (const auto& e : fs::directory_iterator(dir_))
        if (e.path().extension() == ".anneal") out.push_back(e.path());
    return out;
  }
  // The counts of the encodings sharing use_ (CodecParams::ceob_memo).
  struct Counts {
    std::size_t memory_hits, disk_hits, anneals, disk_writes, disk_write_failures;
  };
  Counts counts() const {
    return {use_->memory_hits, use_->disk_hits, use_->anneals, use_->disk_writes, use_->disk_write_failures};
  }
  fs::path dir_;
  std::shared_ptr<CeobMemoUse> use_;
};

void expect_same(const TrainedDictionary& a, const CeobTrace& ta, const TrainedDictionary& b, const CeobTrace& tb,
                 const char* what) {
  EXPECT_EQ(a.values, b.values) << what;
  EXPECT_EQ(a.useful, b.useful) << what;
  EXPECT_EQ(ta.levels, tb.levels) << what;
  EXPECT_EQ(ta.sweeps, tb.sweeps) << what;
  EXPECT_EQ(ta.binariness, tb.binariness) << what;
  EXPECT_EQ(ta.converged, tb.converged) << what;
  EXPECT_EQ(ta.refine_sweeps, tb.refine_sweeps) << what;
  EXPECT_EQ(ta.refine_before, tb.refine_before) << what;
  EXPECT_EQ(ta.refine_after, tb.refine_after) << what;
  EXPECT_EQ(ta.refine_converged, tb.refine_converged) << what;
  EXPECT_EQ(ta.training_size, tb.training_size) << what;
  EXPECT_EQ(ta.kept_start, tb.kept_start) << what;
  EXPECT_EQ(ta.mean_kept, tb.mean_kept) << what;
}

TEST_F(CeobAnnealFile, AnEntryReadBackGivesWhatAnnealingAfreshGives) {
  const HrdfPlane lobes = lobe_plane(40, 16, 8, 3);
  HrdfPlane offset = lobe_plane(48, 16, 8, 31); // near constant: the cluster mean pays here (ceob_test.cpp)
  for (float& v : offset.values) v = 3.0f + 0.02f * v;
  HrdfPlane black(12, 16, 8); // all zero: nothing to train
  const HrdfPlane few = lobe_plane(3, 16, 8, 7); // three HRDFs for four pairs: the refinement converges (4 sweeps)
  CodecParams params{.k = 4, .t = 8, .epsilon = 0.0, .peak = 4.0};
  params.storage_fp16 = true; // as encode_plane sets it: the means' choice measures at storage precision
  params.ceob_memo = use_;
  bool some_mean = false, some_refined = false, some_refine_converged = false;
  for (const HrdfPlane* p : {&lobes, static_cast<const HrdfPlane*>(&offset), static_cast<const HrdfPlane*>(&black), &few}) {
    CeobTrace fresh_trace, first_trace, read_trace, eps_trace, eps_fresh_trace;
    const TrainedDictionary fresh = train_ceob(as_set(*p), params, 9, &fresh_trace, false, /*memo=*/false);
    const Counts s0 = counts();
    const TrainedDictionary first = train_ceob(as_set(*p), params, 9, &first_trace); // anneals, writes the entry
    const Counts s1 = counts();
    EXPECT_EQ(s1.anneals - s0.anneals, 1u);
    EXPECT_EQ(s1.disk_writes - s0.disk_writes, 1u);
    clear_ceob_memo(); // a later process: only the disk has it
    const TrainedDictionary read = train_ceob(as_set(*p), params, 9, &read_trace);
    const Counts s2 = counts();
    EXPECT_EQ(s2.anneals - s1.anneals, 0u);
    EXPECT_EQ(s2.disk_hits - s1.disk_hits, 1u);
    expect_same(first, first_trace, fresh, fresh_trace, "annealed");
    expect_same(read, read_trace, fresh, fresh_trace, "read back");
    // Another epsilon finishes from the entry too, as it would from memory.
    clear_ceob_memo();
    CodecParams eps = params;
    eps.epsilon = 0.01;
    const TrainedDictionary from_disk = train_ceob(as_set(*p), eps, 9, &eps_trace);
    EXPECT_EQ(counts().anneals - s2.anneals, 0u);
    expect_same(from_disk, eps_trace, train_ceob(as_set(*p), eps, 9, &eps_fresh_trace, false, false), eps_fresh_trace,
                "another epsilon");
    some_mean = some_mean || fresh_trace.mean_kept;
    some_refined = some_refined || fresh_trace.refine_sweeps > 0;
    some_refine_converged = some_refine_converged || (fresh_trace.refine_sweeps > 0 && fresh_trace.refine_converged);
  }
  EXPECT_TRUE(some_mean) << "no cluster of the test kept its mean: the flag's round trip went untested";
  EXPECT_TRUE(some_refined) << "no cluster was refined: the refinement fields' round trip went untested";
  EXPECT_TRUE(some_refine_converged) << "no refinement converged: its flag's round trip went untested";
  EXPECT_EQ(entries().size(), 4u);
}

TEST_F(CeobAnnealFile, ADamagedOrTruncatedEntryIsAMissThatAnnealsAgain) {
  const HrdfPlane p = lobe_plane(30, 16, 8, 5);
  CodecParams params{.k = 3, .t = 6, .epsilon = 0.0, .peak = 4.0};
  params.ceob_memo = use_;
  const TrainedDictionary fresh = train_ceob(as_set(p), params, 2, nullptr, false, false);
  train_ceob(as_set(p), params, 2);
  ASSERT_EQ(entries().size(), 1u);
  const fs::path entry = entries().front();
  std::vector<char> bytes;
  {
    std::ifstream in(entry, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto rewrite = [&](const std::vector<char>& b) { std::ofstream(entry, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size())); };
  std::vector<char> flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  std::vector<char> truncated(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 3));
  for (const auto* damaged : {&flipped, &truncated}) {
    rewrite(*damaged);
    clear_ceob_memo();
    const Counts before = counts();
    EXPECT_EQ(train_ceob(as_set(p), params, 2).values, fresh.values);
    EXPECT_EQ(counts().anneals - before.anneals, 1u); // a miss: annealed again
    EXPECT_EQ(counts().disk_hits - before.disk_hits, 0u);
  }
  // ... and rewritten whole: the next process reads it.
  clear_ceob_memo();
  const Counts before = counts();
  EXPECT_EQ(train_ceob(as_set(p), params, 2).values, fresh.values);
  EXPECT_EQ(counts().disk_hits - before.disk_hits, 1u);
}

TEST_F(CeobAnnealFile, AFolderThatCannotBeWrittenIsCountedNotThrown) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "file") << "not a folder";
  const HrdfPlane p = lobe_plane(20, 16, 8, 8);
  CodecParams params{.k = 2, .t = 4, .epsilon = 0.0, .peak = 4.0};
  use_ = std::make_shared<CeobMemoUse>(dir_ / "file" / "cache"); // under a regular file: cannot be created
  params.ceob_memo = use_;
  const Counts before = counts();
  const TrainedDictionary trained = train_ceob(as_set(p), params, 1);
  EXPECT_EQ(trained.values, train_ceob(as_set(p), params, 1, nullptr, false, false).values);
  const Counts after = counts();
  EXPECT_EQ(after.disk_write_failures - before.disk_write_failures, 1u);
  EXPECT_NE(use_->first_write_failure().find((dir_ / "file" / "cache").string()), std::string::npos) << use_->first_write_failure();
  // Another encoding's counts are its own (cooks side by side in one process keep apart).
  CodecParams other = params;
  other.ceob_memo = std::make_shared<CeobMemoUse>();
  train_ceob(as_set(p), other, 1);
  EXPECT_EQ(other.ceob_memo->memory_hits, 1u);
  EXPECT_EQ(counts().memory_hits, after.memory_hits);
}

} // namespace
} // namespace slf::cook
