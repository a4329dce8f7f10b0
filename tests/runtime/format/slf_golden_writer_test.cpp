// Cooker side of the golden bytes: the writer must still produce exactly the frozen v1 files.
// To regenerate after an intended format change (a new major version), run
//   SLF_GOLDEN_OUT=tests/runtime/format/golden_slf.h (then, on the same line)
//     build/tests/slf_cooker_tests --gtest_also_run_disabled_tests --gtest_filter=SlfGolden.DISABLED_Regenerate
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <zstd.h>

#include "golden_slf.h"
#include "slf/cook/slf_writer.h"
#include "slf_test_util.h"

namespace slf::testing {
namespace {

using cook::SectionCompression;
using cook::serialize_slf;

std::string as_array(const char* name, const std::vector<std::byte>& bytes) {
  std::string s = fmt::format("inline constexpr std::array<unsigned char, {}> {}{{\n", bytes.size(), name);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    s += fmt::format("{}0x{:02x},", i % 16 == 0 ? "    " : " ", static_cast<unsigned>(bytes[i]));
    if (i % 16 == 15 || i + 1 == bytes.size()) s += "\n";
  }
  return s + "};\n";
}

TEST(SlfGolden, DISABLED_Regenerate) {
  const char* out = std::getenv("SLF_GOLDEN_OUT");
  ASSERT_NE(out, nullptr) << "set SLF_GOLDEN_OUT to the header to write";
  const auto plain = serialize_slf(tiny_asset(), {.compression = SectionCompression::none});
  const auto zstd = serialize_slf(tiny_asset(), {.compression = SectionCompression::zstd});
  std::ofstream f(out);
  f << "// Golden bytes of the tiny v1 asset (slf_test_util.h: tiny_asset()), written by\n"
       "// SlfGolden.DISABLED_Regenerate (slf_golden_writer_test.cpp). Never edit by hand: these freeze\n"
       "// format version 1.0. kGoldenSlf stores every section uncompressed (so that fixtures can\n"
       "// patch records in place); kGoldenSlfZstd forces zstd on every non-empty\n"
       "// section, and its bytes are those of libzstd kGoldenZstdVersion (zstd's output may change\n"
       "// between versions; the reader must load it whatever the version).\n"
       "#pragma once\n\n#include <array>\n\nnamespace slf::testing {\n\n"
    << fmt::format("inline constexpr unsigned kGoldenZstdVersion = {};\n\n", ZSTD_versionNumber())
    << as_array("kGoldenSlf", plain) << "\n"
    << as_array("kGoldenSlfZstd", zstd) << "\n} // namespace slf::testing\n";
  ASSERT_TRUE(f.good());
}

TEST(SlfGolden, WriterReproducesTheGoldenBytes) {
  EXPECT_EQ(serialize_slf(tiny_asset(), {.compression = SectionCompression::none}), to_bytes(kGoldenSlf));
}

TEST(SlfGolden, WriterReproducesTheZstdGoldenBytes) {
  if (ZSTD_versionNumber() != kGoldenZstdVersion)
    GTEST_SKIP() << "libzstd " << ZSTD_versionNumber() << ", golden from " << kGoldenZstdVersion;
  EXPECT_EQ(serialize_slf(tiny_asset(), {.compression = SectionCompression::zstd}), to_bytes(kGoldenSlfZstd));
}

} // namespace
} // namespace slf::testing
