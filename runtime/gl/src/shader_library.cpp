// SPDX-License-Identifier: Apache-2.0
#include "slf/gl/shader_library.h"

#include <algorithm>
#include <regex>
#include <set>

#include <fmt/format.h>

namespace slf::gl {
namespace {

// #include "x" on a line of its own (leading blanks allowed).
bool parse_include(std::string_view line, std::string& target) {
  std::size_t p = line.find_first_not_of(" \t");
  if (p == std::string_view::npos || line.compare(p, 8, "#include") != 0) return false;
  const std::size_t open = line.find('"', p + 8), close = open == std::string_view::npos ? open : line.find('"', open + 1);
  if (close == std::string_view::npos) return false;
  target = std::string(line.substr(open + 1, close - open - 1));
  return true;
}

struct Assembler {
  AssembledShader out;
  std::set<std::string> done;  // included once each
  std::vector<std::string> stack;
  std::string error;

  int file_number(const std::string& path) {
    const auto it = std::find(out.files.begin(), out.files.end(), path);
    if (it != out.files.end()) return static_cast<int>(it - out.files.begin());
    out.files.push_back(path);
    return static_cast<int>(out.files.size() - 1);
  }

  // Appends `file` from line `first` on (1-based); the #version line is the caller's.
  bool append(const ShaderFile& file, int first) {
    const std::string path(file.path);
    if (std::find(stack.begin(), stack.end(), path) != stack.end()) {
      error = fmt::format("shaders/{}: #include cycle through {}", path, fmt::join(stack, " -> "));
      return false;
    }
    stack.push_back(path);
    const int number = file_number(path);
    out.source += fmt::format("#line {} {}\n", first, number);
    int line_no = 0;
    std::size_t start = 0;
    while (start <= file.source.size()) {
      std::size_t end = file.source.find('\n', start);
      if (end == std::string_view::npos) end = file.source.size();
      const std::string_view line = file.source.substr(start, end - start);
      ++line_no;
      if (line_no >= first) {
        std::string target;
        if (parse_include(line, target)) {
          const ShaderFile* inc = find_shader(target);
          if (inc == nullptr) {
            error = fmt::format("shaders/{}:{}: #include \"{}\": no such shader", path, line_no, target);
            return false;
          }
          if (!done.count(target)) {
            done.insert(target);
            if (!append(*inc, 1)) return false;
          }
          out.source += fmt::format("#line {} {}\n", line_no + 1, number);
        } else {
          out.source.append(line).push_back('\n');
        }
      }
      if (end == file.source.size()) break;
      start = end + 1;
    }
    stack.pop_back();
    return true;
  }
};

} // namespace

const ShaderFile* find_shader(std::string_view path) {
  const auto files = shader_files();
  const auto it = std::lower_bound(files.begin(), files.end(), path,
                                   [](const ShaderFile& f, std::string_view p) { return f.path < p; });
  return it != files.end() && it->path == path ? &*it : nullptr;
}

GlResult<AssembledShader> assemble_shader(std::string_view path, const std::vector<std::string>& defines) {
  const ShaderFile* entry = find_shader(path);
  if (entry == nullptr) return GlResult<AssembledShader>::failure(fmt::format("shaders/{}: no such shader", path));
  // The #version line comes first in the assembled source; only comments and blank lines may
  // precede it in the file (they are dropped: the #line directive keeps line numbers right).
  std::size_t start = 0;
  int line_no = 0;
  std::string_view version;
  while (start < entry->source.size()) {
    std::size_t eol = entry->source.find('\n', start);
    if (eol == std::string_view::npos) eol = entry->source.size();
    const std::string_view line = entry->source.substr(start, eol - start);
    ++line_no;
    const std::size_t text = line.find_first_not_of(" \t");
    if (text != std::string_view::npos && line.compare(text, 8, "#version") == 0) {
      version = line;
      break;
    }
    if (text != std::string_view::npos && line.compare(text, 2, "//") != 0)
      return GlResult<AssembledShader>::failure(
          fmt::format("shaders/{}:{}: an entry point must start with #version (only comments before it)", path, line_no));
    start = eol + 1;
  }
  if (version.empty()) return GlResult<AssembledShader>::failure(fmt::format("shaders/{}: no #version line", path));
  Assembler a;
  a.out.source.append(version).push_back('\n');
  for (const std::string& d : defines) a.out.source += "#define " + d + "\n";
  a.done.insert(std::string(path));
  if (!a.append(*entry, line_no + 1)) return GlResult<AssembledShader>::failure(a.error);
  return std::move(a.out);
}

std::string describe_log(std::string_view log, const AssembledShader& shader) {
  // "0:12(3): error" (Mesa), "0(12) : error" (NVIDIA), "ERROR: 0:12:" (glslang).
  static const std::regex location(R"((\d+)(?::(\d+)\((\d+)\)|\((\d+)\)|:(\d+):))");
  std::string out;
  std::string text(log);
  std::smatch m;
  auto begin = text.cbegin();
  while (std::regex_search(begin, text.cend(), m, location)) {
    out.append(begin, m[0].first);
    const std::size_t file = std::stoul(m[1].str());
    const std::string line = m[2].matched ? m[2].str() : m[4].matched ? m[4].str() : m[5].str();
    if (file < shader.files.size())
      out += fmt::format("shaders/{}:{}{}", shader.files[file], line, m[5].matched ? ":" : "");
    else
      out += m[0].str();
    begin = m[0].second;
  }
  out.append(begin, text.cend());
  return out;
}

} // namespace slf::gl
