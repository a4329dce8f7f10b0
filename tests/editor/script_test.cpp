// SPDX-License-Identifier: Apache-2.0
// Reading scripted runs: a script is a JSON list of objects, and everything else is an error
// naming the file and the step; view sizes parse as WxH within 16..4096.
#include "slf/editor/script.h"

#include <fstream>

#include <gtest/gtest.h>

namespace slf::editor {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(SLF_TEST_WORK_DIR) / "script" / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string error_of(const fs::path& p) {
  try {
    read_script(p);
  } catch (const cook::CookError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted " << p;
  return {};
}

TEST(EditorScript, ReadsAListOfSteps) {
  const auto steps = read_script(write("ok.json", R"([{"clusters": 3}, {"views": ["cpca"]}, {}])"));
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_NE(steps[0].find("clusters"), std::string::npos);
  EXPECT_EQ(steps[2], "{}");
}

TEST(EditorScript, RefusesWhatIsNotAListOfObjects) {
  EXPECT_NE(error_of(write("object.json", R"({"clusters": 3})")).find("must be a JSON list of steps"), std::string::npos);
  EXPECT_NE(error_of(write("number.json", R"([{"clusters": 3}, 7])")).find("step 2: must be a JSON object"), std::string::npos);
  EXPECT_NE(error_of(write("broken.json", R"([{"clusters": )")).find("invalid JSON"), std::string::npos);
  EXPECT_NE(error_of(write("huge.json", std::string(2u << 20, ' '))).find("over the 1 MiB"), std::string::npos);
  try {
    read_script(fs::path(SLF_TEST_WORK_DIR) / "script" / "missing.json");
    ADD_FAILURE() << "read a missing file";
  } catch (const cook::CookError& e) {
    EXPECT_EQ(e.kind(), cook::CookErrorKind::io);
  }
}

TEST(EditorScript, ViewSizesAreWxHWithinRange) {
  EXPECT_EQ(parse_view_size("320x240"), (std::pair{320, 240}));
  EXPECT_EQ(parse_view_size("16x4096"), (std::pair{16, 4096}));
  for (const char* bad : {"", "320", "320x", "x240", "15x240", "320x4097", "320x240x2", "320x240 ", "-320x240", "axb"})
    EXPECT_FALSE(parse_view_size(bad)) << bad;
}

} // namespace
} // namespace slf::editor
