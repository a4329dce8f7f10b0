// SPDX-License-Identifier: Apache-2.0
#include "ceob_anneal_file.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "slf/cook/common/cache_folder.h"
#include "slf/cook/write/staged_file.h"
#include "slf/format/slf_format.h"

namespace slf::cook::detail {
namespace {

using format::get; // little-endian field access, as the .slf format's (slf_format.h)
using format::put;

constexpr std::array<std::byte, 8> kMagic{std::byte{'S'}, std::byte{'L'}, std::byte{'F'}, std::byte{'A'},
                                          std::byte{'N'}, std::byte{'N'}, std::byte{'L'}, std::byte{'2'}};
constexpr std::uint32_t kBlack = 1, kMeanKept = 2, kConverged = 4, kRefineConverged = 8;
// Field offsets (the header comment's order), then the start pairs' count at kStartCount.
constexpr std::size_t kFlags = 8, kLevels = 12, kSweeps = 16, kBinariness = 20, kTraining = 28, kRefineSweeps = 36,
                      kRefineBefore = 40, kRefineAfter = 48, kStartCount = 56;
// Everything but the floats: the fields, two counts and the checksum.
constexpr std::size_t kFixedBytes = kStartCount + 8 + 8 + 8;

// Writes `values` with its count at `at`; returns the offset after them.
std::size_t put_floats(std::span<std::byte> out, std::size_t at, const std::vector<float>& values) {
  put(out, at, std::uint64_t{values.size()});
  at += 8;
  for (float v : values) {
    put(out, at, v);
    at += sizeof v;
  }
  return at;
}

// Reads a count that must be `floats` (or 0 where `may_be_empty`) and that many values.
bool get_floats(std::span<const std::byte> in, std::size_t& at, std::vector<float>& out, std::size_t floats, bool may_be_empty) {
  const auto count = get<std::uint64_t>(in, at);
  at += 8;
  if (count != floats && !(may_be_empty && count == 0)) return false;
  out.resize(static_cast<std::size_t>(count));
  for (float& v : out) {
    v = get<float>(in, at);
    at += sizeof v;
  }
  return true;
}

} // namespace

std::filesystem::path anneal_file_path(const std::filesystem::path& dir, XXH128_hash_t key) {
  return dir / (fmt::format("{:016x}{:016x}", key.high64, key.low64) + ".anneal");
}

std::optional<AnnealedPairs> load_annealed(const std::filesystem::path& dir, XXH128_hash_t key, std::size_t floats) {
  const std::filesystem::path path = anneal_file_path(dir, key);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  // Only the two sizes an entry of `floats` values can have (trained pairs or none) are read:
  // a damaged or foreign file costs no allocation, and every offset below is in range.
  const std::uintmax_t one = kFixedBytes + floats * sizeof(float), two = one + floats * sizeof(float);
  if (ec || (size != one && size != two)) return std::nullopt;
  std::vector<std::byte> bytes(static_cast<std::size_t>(size));
  std::ifstream file(path, std::ios::binary);
  if (!file.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) return std::nullopt;
  const std::span<const std::byte> in(bytes);
  const std::size_t body = in.size() - 8;
  if (!std::equal(kMagic.begin(), kMagic.end(), in.begin()) || get<std::uint64_t>(in, body) != XXH3_64bits(in.data(), body))
    return std::nullopt;
  AnnealedPairs out;
  std::size_t at = kStartCount;
  if (!get_floats(in, at, out.start, floats, false) || !get_floats(in, at, out.trained, floats, true) || at != body)
    return std::nullopt;
  const auto flags = get<std::uint32_t>(in, kFlags);
  out.black = (flags & kBlack) != 0;
  out.mean_kept = out.trace.mean_kept = (flags & kMeanKept) != 0;
  out.trace.converged = (flags & kConverged) != 0;
  out.trace.levels = get<std::int32_t>(in, kLevels);
  out.trace.sweeps = get<std::int32_t>(in, kSweeps);
  out.trace.binariness = get<double>(in, kBinariness);
  out.trace.training_size = static_cast<std::size_t>(get<std::uint64_t>(in, kTraining));
  out.trace.refine_sweeps = get<std::int32_t>(in, kRefineSweeps);
  out.trace.refine_before = get<double>(in, kRefineBefore);
  out.trace.refine_after = get<double>(in, kRefineAfter);
  out.trace.refine_converged = (flags & kRefineConverged) != 0;
  mark_cache_entry_used(path);
  return out;
}

void store_annealed(const std::filesystem::path& dir, XXH128_hash_t key, const AnnealedPairs& pairs) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the cache folder: {}", dir.string(), ec.message()));
  std::vector<std::byte> bytes(kFixedBytes + (pairs.start.size() + pairs.trained.size()) * sizeof(float));
  const std::span<std::byte> out(bytes);
  std::copy(kMagic.begin(), kMagic.end(), out.begin());
  put(out, kFlags, (pairs.black ? kBlack : 0u) | (pairs.mean_kept ? kMeanKept : 0u) | (pairs.trace.converged ? kConverged : 0u) |
                       (pairs.trace.refine_converged ? kRefineConverged : 0u));
  put(out, kLevels, std::int32_t{pairs.trace.levels});
  put(out, kSweeps, std::int32_t{pairs.trace.sweeps});
  put(out, kBinariness, pairs.trace.binariness);
  put(out, kTraining, std::uint64_t{pairs.trace.training_size});
  put(out, kRefineSweeps, std::int32_t{pairs.trace.refine_sweeps});
  put(out, kRefineBefore, pairs.trace.refine_before);
  put(out, kRefineAfter, pairs.trace.refine_after);
  const std::size_t body = put_floats(out, put_floats(out, kStartCount, pairs.start), pairs.trained);
  put(out, body, std::uint64_t{XXH3_64bits(bytes.data(), body)});
  write_file_atomically(anneal_file_path(dir, key), std::span<const std::byte>(bytes));
}

} // namespace slf::cook::detail
