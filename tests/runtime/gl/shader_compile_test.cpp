// SPDX-License-Identifier: Apache-2.0
// Every shader compiles with glslangValidator (STYLE.md 11), with each method defined: no GL
// context needed, so this runs wherever the tests do. The library's own assembly is what is
// checked (embedded files, #includes resolved), exactly what a driver receives.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "slf/gl/material.h"
#include "slf/gl/shader_library.h"

namespace slf::gl {
namespace {

namespace fs = std::filesystem;

bool is_entry(std::string_view path) {
  return path.ends_with(".vert") || path.ends_with(".frag") || path.ends_with(".comp");
}

// Runs glslangValidator on `source` as the stage its extension names; returns its output and
// whether it accepted the shader.
std::pair<bool, std::string> validate(const std::string& path, const std::string& source) {
  const fs::path dir = fs::temp_directory_path() / ("slf_glslang_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / fs::path(path).filename();
  std::ofstream(file) << source;
  const fs::path log = dir / "log.txt";
  const std::string command = std::string(SLF_GLSLANG) + " " + file.string() + " > " + log.string() + " 2>&1";
  const int rc = std::system(command.c_str());
  std::ifstream in(log);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove_all(dir);
  return {rc == 0, text};
}

TEST(ShaderLibrary, EveryEntryPointCompilesForEveryMethod) {
  int checked = 0;
  for (const ShaderFile& f : shader_files()) {
    if (!is_entry(f.path)) continue;
    for (const MethodTraits& m : method_table()) {
      auto assembled = assemble_shader(f.path, method_defines(m.method));
      ASSERT_TRUE(assembled) << assembled.error();
      const auto [ok, log] = validate(std::string(f.path), assembled.value().source);
      EXPECT_TRUE(ok) << f.path << " with " << m.name << ":\n" << describe_log(log, assembled.value());
      ++checked;
    }
  }
  EXPECT_GE(checked, 5 * kMethodCount); // material .vert/.frag, display .vert/.frag, the test .comp
}

TEST(ShaderLibrary, IncludesResolveAndErrorsNameTheFile) {
  auto bad = assemble_shader("no_such.frag");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("shaders/no_such.frag: no such shader"), std::string::npos) << bad.error();
  auto ok = assemble_shader("slf_material.frag", method_defines(Method::ceob));
  ASSERT_TRUE(ok) << ok.error();
  const std::string& s = ok.value().source;
  EXPECT_EQ(s.find("#include"), std::string::npos) << "every #include is resolved";
  EXPECT_EQ(s.rfind("#version 450 core", 0), 0u);
  EXPECT_NE(s.find("#define SLF_METHOD SLF_METHOD_CEOB"), std::string::npos);
  // A compiler's location maps back to the file: source string 0 is the entry point.
  const std::string log = describe_log("0:12(5): error: 'x' undeclared", ok.value());
  EXPECT_EQ(log, "shaders/slf_material.frag:12: error: 'x' undeclared");
  // The layout header every side shares is embedded too.
  EXPECT_NE(find_shader("slf_layout.h"), nullptr);
}

} // namespace
} // namespace slf::gl
