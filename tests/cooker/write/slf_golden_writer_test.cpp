// SPDX-License-Identifier: Apache-2.0
// Cooker side of the golden bytes: the writer must still produce exactly the frozen files of
// the current version (golden_slf.h, format 1.2). To regenerate after an intended format
// change (a new version), first keep the previous bytes for the reader's compatibility tests
// (as golden_slf_1_0.h and golden_slf_1_1.h keep 1.0's and 1.1's), then run
//   SLF_GOLDEN_OUT=tests/runtime/format/golden_slf.h (then, on the same line)
//     build/tests/slf_cooker_tests --gtest_also_run_disabled_tests --gtest_filter=SlfGolden.DISABLED_Regenerate
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <zstd.h>

#include "runtime/format/golden_slf.h"
#include "slf/cook/write/slf_writer.h"
#include "runtime/format/slf_test_util.h"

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
  f << "// SPDX-License-Identifier: Apache-2.0\n"
       "// Golden bytes of the tiny asset (slf_test_util.h: tiny_asset(), with its sample lookup),\n"
       "// written by SlfGolden.DISABLED_Regenerate (slf_golden_writer_test.cpp). Never edit by hand:\n"
       << fmt::format("// these freeze format version {}.{} (golden_slf_1_0.h and golden_slf_1_1.h keep the earlier\n"
                      "// versions'). kGoldenSlf stores every\n",
                      format::kMajorVersion, format::kMinorVersion)
    << "// section uncompressed (so that fixtures can patch records in place); kGoldenSlfZstd forces\n"
       "// zstd on every non-empty section, and its bytes are those of libzstd kGoldenZstdVersion\n"
       "// (zstd's output may change between versions; the reader must load it whatever the version).\n"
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
