// SPDX-License-Identifier: Apache-2.0
// Quality pinned by a checked-in table (STYLE.md 9, like basis_universal's test mode): a small
// rate-distortion sweep of every codec on the synthetic Figure 4 sphere, compared row by row
// with tests/data/quality_table.csv within +-0.3 dB of Eq. 5 PSNR and +-1 % of bytes. A codec
// change that moves quality or size shows up as a failing row, with the old and new numbers.
//
// Disabled in the unit run (it takes several seconds); CTest runs it as `quality.sweep` (label
// `quality`). scripts/pin-quality regenerates the table after an intended change: it runs this
// test with SLF_WRITE_QUALITY_TABLE set, which writes the table instead of comparing.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "slf/cook/eval/evaluation.h"
#include "slf/cook/eval/synthetic_fig4.h"
#include "slf/cook/write/staged_file.h"

namespace slf::cook {
namespace {

constexpr double kPsnrTolerance = 0.3;   // dB
constexpr double kBytesTolerance = 0.01; // relative

using Key = std::tuple<double, std::string, std::uint32_t>; // roughness, method, coefficients
struct Pinned {
  double psnr_eq5 = 0.0;
  std::size_t bytes = 0;
};

std::vector<SweepRow> sweep() {
  SweepConfig config;
  config.coefficients = {4, 8, 16};
  config.clusters = 4;
  config.exemplars = 8;
  config.atoms = 16;
  config.ksvd_iterations = 4;
  config.threads = 2;
  std::vector<SweepRow> rows;
  for (double alpha : {0.05, 0.005}) {
    Fig4Params p;
    p.roughness = alpha;
    p.spatial = 10;
    p.m1 = 16;
    p.m2 = 8;
    p.cell_samples = 2;
    p.light_samples = 4;
    p.threads = 2;
    const RawSlf slf = make_fig4_sphere(p);
    const auto r = run_sweep(slf.plane(PlaneId::y), slf.peak, slf.name, alpha, config);
    rows.insert(rows.end(), r.begin(), r.end());
  }
  return rows;
}

std::filesystem::path table_path() { return std::filesystem::path(SLF_QUALITY_TABLE); }

std::map<Key, Pinned> read_table() {
  std::map<Key, Pinned> out;
  std::ifstream in(table_path());
  std::string line;
  std::getline(in, line); // header
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream s(line);
    std::string alpha, method, t, psnr, bytes;
    std::getline(s, alpha, ',');
    std::getline(s, method, ',');
    std::getline(s, t, ',');
    std::getline(s, psnr, ',');
    std::getline(s, bytes, ',');
    out[{std::stod(alpha), method, static_cast<std::uint32_t>(std::stoul(t))}] = {std::stod(psnr), std::stoull(bytes)};
  }
  return out;
}

TEST(QualityPin, DISABLED_SweepMatchesTheTable) {
  const std::vector<SweepRow> rows = sweep();
  if (const char* write = std::getenv("SLF_WRITE_QUALITY_TABLE"); write && *write) {
    std::string csv = "roughness,method,coefficients,psnr_eq5,bytes\n";
    for (const SweepRow& r : rows)
      csv += fmt::format("{:g},{},{},{:.2f},{}\n", r.roughness, method_name(r.method), r.coefficients, r.metrics.psnr_eq5,
                         r.bytes);
    write_file_atomically(table_path(), std::as_bytes(std::span(csv)));
    GTEST_SUCCEED() << "wrote " << table_path();
    return;
  }
  const std::map<Key, Pinned> table = read_table();
  ASSERT_FALSE(table.empty()) << table_path() << " is missing or empty (scripts/pin-quality writes it)";
  EXPECT_EQ(table.size(), rows.size()) << "the table and the sweep have different rows";
  for (const SweepRow& r : rows) {
    const Key key{r.roughness, std::string(method_name(r.method)), r.coefficients};
    const auto it = table.find(key);
    if (it == table.end()) {
      ADD_FAILURE() << "no pinned row for alpha " << r.roughness << " " << method_name(r.method) << " t " << r.coefficients;
      continue;
    }
    const std::string row = fmt::format("alpha {:g} {} t {}", r.roughness, method_name(r.method), r.coefficients);
    EXPECT_NEAR(r.metrics.psnr_eq5, it->second.psnr_eq5, kPsnrTolerance) << row << " (PSNR Eq. 5, dB)";
    EXPECT_NEAR(static_cast<double>(r.bytes), static_cast<double>(it->second.bytes), kBytesTolerance * it->second.bytes)
        << row << " (bytes)";
  }
}

} // namespace
} // namespace slf::cook
