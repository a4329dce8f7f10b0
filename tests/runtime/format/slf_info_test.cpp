// SPDX-License-Identifier: Apache-2.0
// slf-info as a process: one deliberately broken fixture per diagnostic id (STYLE 7), each
// made from the golden bytes by patching, with its exact expected `--validate` output and exit
// code; plus the info and JSON outputs and the argument errors.
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "golden_slf.h"
#include "golden_slf_1_0.h"
#include "slf/format/slf_diagnostics.h"
#include "slf_test_util.h"

namespace slf::testing {
namespace {

using format::SectionType;
namespace hf = format::header_field;

std::filesystem::path info_dir() {
  const std::filesystem::path dir = std::filesystem::path(SLF_TEST_WORK_DIR) / "slf_info";
  std::filesystem::create_directories(dir);
  return dir;
}

struct ToolRun {
  int exit_code = -1;
  std::string out;
};

// Runs slf-info in the fixtures' folder, so that messages hold the bare file name.
ToolRun slf_info(const std::string& args) {
  const auto dir = info_dir();
  // One output file per process and call: CTest runs these tests in parallel processes.
  static int calls = 0;
  const std::string out = "out_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".txt";
  const std::string cmd = "cd '" + dir.string() + "' && '" SLF_INFO_PATH "' " + args + " > " + out + " 2>&1";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  {
    std::ifstream in(dir / out);
    r.out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::filesystem::remove(dir / out);
  return r;
}

void write(const std::string& name, const std::vector<std::byte>& bytes) {
  std::ofstream(info_dir() / name, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::vector<std::byte> golden() { return to_bytes(kGoldenSlf); }
std::vector<std::byte> golden_zstd() { return to_bytes(kGoldenSlfZstd); }

std::vector<std::byte> header_patch(std::vector<std::byte> b, std::size_t field, auto value, bool reseal = true) {
  format::put(std::span(b), field, value);
  if (reseal) reseal_header(b);
  return b;
}
std::vector<std::byte> entry_patch(std::vector<std::byte> b, std::size_t i, const std::function<void(format::SectionEntry&)>& f) {
  auto e = entry(b, i);
  f(e);
  set_entry(b, i, e);
  reseal_header(b);
  return b;
}
// Patches bytes inside a section's payload (relative offset) and re-seals its checksum.
std::vector<std::byte> payload_patch(std::vector<std::byte> b, SectionType type, std::uint8_t plane, std::size_t at, auto value) {
  const std::size_t i = find_section(b, type, plane);
  format::put(std::span(b), entry(b, i).offset + at, value);
  reseal_section(b, i);
  return b;
}

struct Fixture {
  Diag id;
  std::function<std::vector<std::byte>()> make; // nullptr: no file at all
  int exit_code;
};

const std::vector<Fixture>& fixtures() {
  static const std::vector<Fixture> f = {
      {Diag::io_error, nullptr, 3},
      {Diag::truncated_header, [] { auto b = golden(); b.resize(20); return b; }, 1},
      {Diag::bad_magic, [] { auto b = golden(); b[1] = std::byte{'X'}; return b; }, 1},
      {Diag::unsupported_version, [] { return header_patch(golden(), hf::major, std::uint16_t{2}); }, 1},
      {Diag::bad_header_size, [] { return header_patch(golden(), hf::header_size, std::uint32_t{72}); }, 1},
      {Diag::table_out_of_bounds, [] { return header_patch(golden(), hf::section_count, std::uint32_t{1000}, false); }, 1},
      {Diag::header_checksum, [] { auto b = golden(); b[format::kHeaderSize + 3 * 48 + 20] ^= std::byte{4}; return b; }, 1},
      {Diag::header_reserved, [] { return header_patch(golden(), hf::reserved, std::uint64_t{1}); }, 1},
      {Diag::unknown_required_feature, [] { return header_patch(golden(), hf::required_features, std::uint64_t{1} << 5); }, 1},
      {Diag::file_size_mismatch, [] { auto b = golden(); b.resize(b.size() + 16); return b; }, 1},
      {Diag::section_reserved, [] { return entry_patch(golden(), 2, [](auto& e) { e.reserved1 = 1; }); }, 1},
      {Diag::bad_compression, [] { return entry_patch(golden(), 2, [](auto& e) { e.compression = format::Compression{5}; }); }, 1},
      {Diag::section_misaligned, [] { return entry_patch(golden(), 2, [](auto& e) { e.offset += 8; }); }, 1},
      {Diag::section_out_of_bounds, [] { return entry_patch(golden(), 19, [](auto& e) { e.offset += 4096; }); }, 1},
      {Diag::section_overlap, [] { auto b = golden(); auto o = entry(b, 2).offset; return entry_patch(b, 3, [o](auto& e) { e.offset = o; }); }, 1},
      {Diag::nonzero_padding, [] { auto b = golden(); auto e = entry(b, 0); b[e.offset + e.stored_size] = std::byte{1}; return b; }, 1},
      {Diag::bad_section_id, [] { return entry_patch(golden(), 2, [](auto& e) { e.object = 3; }); }, 1},
      {Diag::duplicate_section, [] { return entry_patch(golden(), 4, [](auto& e) { e.plane = 0; }); }, 1},
      {Diag::section_checksum, [] { auto b = golden(); b[entry(b, find_section(b, SectionType::coefficient_values, 0)).offset + 1] ^= std::byte{0x40}; return b; }, 1},
      {Diag::section_too_large, [] { auto b = golden_zstd(); return entry_patch(b, find_section(b, SectionType::dictionary, 0), [](auto& e) { e.size = std::uint64_t{1} << 40; }); }, 1},
      {Diag::decompression_failed, [] { auto b = golden_zstd(); return entry_patch(b, find_section(b, SectionType::dictionary, 0), [](auto& e) { e.size = 100; }); }, 1},
      {Diag::missing_section, [] { auto b = golden(); return entry_patch(b, find_section(b, SectionType::coefficient_values, 0), [](auto& e) { e.type = 200; }); }, 1},
      {Diag::unexpected_section, [] { auto b = golden(); return entry_patch(b, find_section(b, SectionType::coefficient_counts, 0), [](auto& e) { e.plane = 1; }); }, 1},
      {Diag::bad_section_size, [] { return payload_patch(golden(), SectionType::object_info, format::kNoPlane, format::object_field::name_length, std::uint32_t{3}); }, 1},
      {Diag::bad_object_info, [] { return payload_patch(golden(), SectionType::object_info, format::kNoPlane, format::object_field::placement, std::uint8_t{9}); }, 1},
      {Diag::bad_plane_info, [] { return payload_patch(golden(), SectionType::plane_info, 0, format::plane_field::method, std::uint8_t{9}); }, 1},
      {Diag::bad_coefficient_counts, [] { return payload_patch(golden(), SectionType::coefficient_counts, 0, 0, std::uint8_t{0xFF}); }, 1},
      {Diag::bad_lod_table, [] { return payload_patch(golden(), SectionType::lod_table, 0, 8, std::uint64_t{3}); }, 1},
      {Diag::invalid_plane, [] { return payload_patch(golden(), SectionType::coefficient_values, 0, 0, std::uint16_t{0x7E00}); }, 1},
      {Diag::limit_exceeded, [] { return payload_patch(golden(), SectionType::plane_info, 0, format::plane_field::n, std::uint64_t{1} << 40); }, 1},
      // The lookup's first 3-bit entry (byte 0 is 0x81: entries 1, 0, ...) set to 7: HRDF 6 of 5.
      {Diag::bad_sample_lookup, [] { return payload_patch(golden(), SectionType::sample_lookup, format::kNoPlane, 0, std::uint8_t{0x87}); }, 1},
  };
  return f;
}

// Exact `slf-info <fixture> --validate` output per id (regenerate by running this test with
// SLF_PRINT_EXPECTED=1 after an intended change, and review the diff).
std::string expected_output(Diag id) {
  static const std::array<const char*, kDiagCount> expected{
      /* SLF001 */ R"(SLF001 io-error.slf: file at byte 0: cannot open: No such file or directory
io-error.slf: invalid (1 problem)
)",
      /* SLF002 */ R"(SLF002 truncated-header.slf: header at byte 0: file is 20 bytes, shorter than the 64-byte header
truncated-header.slf: invalid (1 problem)
)",
      /* SLF003 */ R"(SLF003 bad-magic.slf: header at byte 0: not an .slf file (bad magic)
bad-magic.slf: invalid (1 problem)
)",
      /* SLF004 */ R"(SLF004 unsupported-version.slf: header at byte 8: format version 2.2, this reader reads major version 1
unsupported-version.slf: invalid (1 problem)
)",
      /* SLF005 */ R"(SLF005 bad-header-size.slf: header at byte 12: header size 72 (a multiple of 16, at least 64, within the 1928-byte file)
bad-header-size.slf: invalid (1 problem)
)",
      /* SLF006 */ R"(SLF006 table-out-of-bounds.slf: header at byte 40: section table of 1000 entries ends at byte 48064, past the end of the 1928-byte file
table-out-of-bounds.slf: invalid (1 problem)
)",
      /* SLF007 */ R"(SLF007 header-checksum.slf: header at byte 56: header checksum mismatch (stored 0x5f74adde0210bc32, computed 0x38f12af1690cc7e7)
header-checksum.slf: invalid (1 problem)
)",
      /* SLF008 */ R"(SLF008 header-reserved.slf: header at byte 48: reserved field is 0x1, must be 0
header-reserved.slf: invalid (1 problem)
)",
      /* SLF009 */ R"(SLF009 unknown-required-feature.slf: header at byte 16: unknown required feature bits 0x20
unknown-required-feature.slf: invalid (1 problem)
)",
      /* SLF010 */ R"(SLF010 file-size-mismatch.slf: header at byte 32: header says 1928 bytes, the file has 1944
file-size-mismatch.slf: invalid (1 problem)
)",
      /* SLF011 */ R"(SLF011 section-reserved.slf: section table entry 2 at byte 172: reserved field is not 0
section-reserved.slf: invalid (1 problem)
)",
      /* SLF012 */ R"(SLF012 bad-compression.slf: section table entry 2 at byte 169: unknown compression 5
bad-compression.slf: invalid (1 problem)
)",
      /* SLF013 */ R"(SLF013 section-misaligned.slf: section table entry 2 at byte 176: offset 1224 is not a multiple of 16
section-misaligned.slf: invalid (1 problem)
)",
      /* SLF014 */ R"(SLF014 section-out-of-bounds.slf: section table entry 19 at byte 992: bytes [5984, 5984+40) extend past the end of the 1928-byte file
section-out-of-bounds.slf: invalid (1 problem)
)",
      /* SLF015 */ R"(SLF015 section-overlap.slf: section table entry 3 at byte 224: starts at byte 1216, before the end of section 2 at byte 1248
section-overlap.slf: invalid (1 problem)
)",
      /* SLF016 */ R"(SLF016 nonzero-padding.slf: padding before section 1 at byte 1116: padding byte is 0x01, must be 0
nonzero-padding.slf: invalid (1 problem)
)",
      /* SLF017 */ R"(SLF017 bad-section-id.slf: section table entry 2 at byte 164: object 3 >= object count 1
bad-section-id.slf: invalid (1 problem)
)",
      /* SLF018 */ R"(SLF018 duplicate-section.slf: section table entry 4 at byte 256: same type, object and plane as section 2
duplicate-section.slf: invalid (1 problem)
)",
      /* SLF019 */ R"(SLF019 section-checksum.slf: section 12 (object 0 plane Y coefficient values) at byte 1776: checksum mismatch (stored 0x009282eb1546a32f, computed 0x3820d47bb868e1e3)
section-checksum.slf: invalid (1 problem)
)",
      /* SLF020 */ R"(SLF020 section-too-large.slf: section 11 (object 0 plane Y dictionary) at byte 1440: declares 1099511627776 uncompressed bytes, over the reader's limit of 1073741824
section-too-large.slf: invalid (1 problem)
)",
      /* SLF021 */ R"(SLF021 decompression-failed.slf: section 11 (object 0 plane Y dictionary) at byte 1440: zstd frame holds 192 bytes, the section declares 100
decompression-failed.slf: invalid (1 problem)
)",
      /* SLF022 */ R"(SLF022 missing-section.slf: object 0 plane Y at byte 64: no coefficient values section
missing-section.slf: invalid (1 problem)
)",
      /* SLF023 */ R"(SLF023 unexpected-section.slf: section 10 (object 0 plane Cb coefficient counts) at byte 544: the plane record rules out a coefficient counts section
unexpected-section.slf: invalid (1 problem)
)",
      /* SLF024 */ R"(SLF024 bad-section-size.slf: section 0 (object 0 object info) at byte 1024: name of 3 bytes, but the section holds 4 after the record
bad-section-size.slf: invalid (1 problem)
)",
      /* SLF025 */ R"(SLF025 bad-object-info.slf: section 0 (object 0 object info) at byte 1028: unknown placement kind 9
bad-object-info.slf: invalid (1 problem)
)",
      /* SLF026 */ R"(SLF026 bad-plane-info.slf: section 1 (object 0 plane Y plane info) at byte 1120: unknown method 9
bad-plane-info.slf: invalid (1 problem)
)",
      /* SLF027 */ R"(SLF027 bad-coefficient-counts.slf: section 10 (object 0 plane Y coefficient counts) at byte 1568: counts sum to 14 with largest 3, the plane record says 8 and 3
bad-coefficient-counts.slf: invalid (1 problem)
)",
      /* SLF028 */ R"(SLF028 bad-lod-table.slf: section 2 (object 0 plane Y LOD table) at byte 1224: layer 1 starts at coefficient 3, the counts give 4
bad-lod-table.slf: invalid (1 problem)
)",
      /* SLF029 */ R"(SLF029 invalid-plane.slf: section 1 (object 0 plane Y plane info) at byte 1120: plane Y: HRDF 0: coefficient 0 is not finite
invalid-plane.slf: invalid (1 problem)
)",
      /* SLF030 */ R"(SLF030 limit-exceeded.slf: object 0 at byte 1120: decoding needs about 24189255812316 bytes, over the reader's limit of 4294967296
limit-exceeded.slf: invalid (1 problem)
)",
      /* SLF031 */ R"(SLF031 bad-sample-lookup.slf: section 7 (object 0 sample lookup) at byte 1520: texel (0, 0) names HRDF 6, the object has 5
bad-sample-lookup.slf: invalid (1 problem)
)",
  };
  return expected[static_cast<std::size_t>(id) - 1];
}

std::string fixture_name(Diag id) { return std::string(diag_name(id)) + ".slf"; }

TEST(SlfInfoDiagnostics, OneFixturePerId) {
  ASSERT_EQ(fixtures().size(), kDiagCount);
  for (std::size_t i = 0; i < fixtures().size(); ++i) EXPECT_EQ(static_cast<std::size_t>(fixtures()[i].id), i + 1);
}

TEST(SlfInfoDiagnostics, EachFixtureGivesItsDiagnostic) {
  const bool print = std::getenv("SLF_PRINT_EXPECTED") != nullptr;
  for (const Fixture& f : fixtures()) {
    const std::string name = fixture_name(f.id);
    std::filesystem::remove(info_dir() / name);
    if (f.make) write(name, f.make());
    const ToolRun r = slf_info(name + " --validate");
    if (print) {
      std::printf("      /* %s */ R\"(%s)\",\n", diag_code(f.id).c_str(), r.out.c_str());
      continue;
    }
    SCOPED_TRACE(name);
    EXPECT_EQ(r.exit_code, f.exit_code);
    EXPECT_EQ(r.out.rfind(diag_code(f.id) + " " + name + ": ", 0), 0u) << r.out;
    EXPECT_EQ(r.out, expected_output(f.id));
  }
}

TEST(SlfInfo, GoldenIsValid) {
  write("golden.slf", golden());
  const ToolRun v = slf_info("golden.slf --validate");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out, "golden.slf: valid\n");
  const ToolRun i = slf_info("golden.slf");
  EXPECT_EQ(i.exit_code, 0);
  EXPECT_NE(i.out.find("golden.slf: .slf 1.2, " + std::to_string(kGoldenSlf.size()) + " bytes, 20 sections, 1 object"),
            std::string::npos)
      << i.out;
  EXPECT_NE(i.out.find("object 0 'tiny': placement texel-grid 4x2 (0 vertices), UV set 1, sample lookup of 8 entries (5 with an HRDF);"),
            std::string::npos)
      << i.out;
  EXPECT_NE(i.out.find("  7  sample lookup             0     -"), std::string::npos) << i.out;
  EXPECT_NE(i.out.find("Cb  cpca"), std::string::npos) << i.out;
  // A 1.0 file: no lookup.
  write("golden_1_0.slf", to_bytes(kGoldenSlf10));
  EXPECT_EQ(slf_info("golden_1_0.slf --validate").out, "golden_1_0.slf: valid\n");
  const ToolRun old = slf_info("golden_1_0.slf");
  EXPECT_EQ(old.exit_code, 0);
  EXPECT_NE(old.out.find("golden_1_0.slf: .slf 1.0, 1832 bytes, 19 sections, 1 object"), std::string::npos) << old.out;
  EXPECT_NE(old.out.find("UV set 1, no sample lookup;"), std::string::npos) << old.out;
}

TEST(SlfInfo, Json) {
  write("golden_zstd.slf", golden_zstd());
  const ToolRun i = slf_info("golden_zstd.slf --json");
  ASSERT_EQ(i.exit_code, 0) << i.out;
  const auto j = nlohmann::json::parse(i.out);
  EXPECT_EQ(j["header"]["version"], "1.2");
  EXPECT_EQ(j["sections"].size(), 20u);
  EXPECT_EQ(j["sections"][7]["type"], "sample lookup");
  EXPECT_EQ(j["sections"][7]["plane"], nullptr);
  EXPECT_EQ(j["objects"][0]["name"], "tiny");
  EXPECT_EQ(j["objects"][0]["planes"][0]["cluster_means"], 2); // both of Y's clusters have one
  EXPECT_EQ(j["objects"][0]["planes"][1]["cluster_means"], 0); // CPCA: its means are its own
  EXPECT_EQ(j["objects"][0]["placement"]["lookup"]["present"], true);
  EXPECT_EQ(j["objects"][0]["placement"]["lookup"]["entries"], 8);
  EXPECT_EQ(j["objects"][0]["placement"]["lookup"]["mapped"], 5);
  EXPECT_EQ(j["objects"][0]["planes"][0]["method"], "ceob");
  EXPECT_EQ(j["objects"][0]["planes"][0]["lod_layers"], 3);
  EXPECT_EQ(j["objects"][0]["planes"][1]["subsample"], 2);

  write("bad.slf", fixtures()[18].make());
  const ToolRun v = slf_info("bad.slf --validate --json");
  EXPECT_EQ(v.exit_code, 1);
  const auto d = nlohmann::json::parse(v.out);
  EXPECT_FALSE(d["valid"]);
  ASSERT_EQ(d["diagnostics"].size(), 1u);
  EXPECT_EQ(d["diagnostics"][0]["id"], "SLF019");
  EXPECT_EQ(d["diagnostics"][0]["name"], "section-checksum");

  write("golden_1_0.slf", to_bytes(kGoldenSlf10));
  const ToolRun old = slf_info("golden_1_0.slf --json");
  ASSERT_EQ(old.exit_code, 0) << old.out;
  const auto o = nlohmann::json::parse(old.out);
  EXPECT_EQ(o["header"]["version"], "1.0");
  EXPECT_EQ(o["objects"][0]["placement"]["lookup"]["present"], false);
  EXPECT_EQ(o["objects"][0]["placement"]["lookup"]["entries"], 0);
}

TEST(SlfInfo, ReportsEveryIndependentProblem) {
  // Two payload checksums broken in different planes: both reported, in table order.
  auto b = golden();
  b[entry(b, find_section(b, SectionType::dictionary, 1)).offset] ^= std::byte{1};
  b[entry(b, find_section(b, SectionType::coefficient_values, 2)).offset] ^= std::byte{1};
  write("two.slf", b);
  const ToolRun v = slf_info("two.slf --validate");
  EXPECT_EQ(v.exit_code, 1);
  EXPECT_NE(v.out.find("SLF019 two.slf: section 15 (object 0 plane Cb dictionary)"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("SLF019 two.slf: section 19 (object 0 plane Cr coefficient values)"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("two.slf: invalid (2 problems)"), std::string::npos) << v.out;
  // Without --validate, the first problem is an error on stderr.
  const ToolRun i = slf_info("two.slf");
  EXPECT_EQ(i.exit_code, 1);
  EXPECT_EQ(i.out.rfind("slf-info: error: two.slf: section 15", 0), 0u) << i.out;
}

TEST(SlfInfo, ArgumentErrorsExitWith2) {
  EXPECT_EQ(slf_info("").exit_code, 2);
  EXPECT_EQ(slf_info("golden.slf --frobnicate").exit_code, 2);
  EXPECT_EQ(slf_info("--help").exit_code, 0);
  EXPECT_EQ(slf_info("missing.slf").exit_code, 3);
}

} // namespace
} // namespace slf::testing
