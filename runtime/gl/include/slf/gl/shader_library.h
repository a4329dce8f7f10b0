// SPDX-License-Identifier: Apache-2.0
// The shaders of shaders/, embedded in the library at build time, and their assembly: a
// #version line, the caller's #defines, and every #include "path" resolved recursively
// (relative to shaders/), each included file once (its include guard aside) and each followed
// by a #line directive so that compiler messages map back to the file and line
// (describe_log). An engine needs neither the shader files nor
// GL_ARB_shading_language_include at run time. Thread-safe: everything here is immutable.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "slf/gl/gl_result.h"

namespace slf::gl {

struct ShaderFile {
  std::string_view path;   // relative to shaders/: "decode/ceob.glsl"
  std::string_view source;
};

// Every embedded file, sorted by path (generated: runtime/gl/cmake/embed_shaders.cmake).
std::span<const ShaderFile> shader_files();
// The file at `path`, or nullptr.
const ShaderFile* find_shader(std::string_view path);

struct AssembledShader {
  std::string source;             // ready for glShaderSource
  std::vector<std::string> files; // source-string number k of the #line directives is files[k]
};

// Assembles entry point `path` (a .vert, .frag or .comp whose first line is #version) with
// `defines` ("SLF_METHOD SLF_METHOD_CEOB" becomes "#define SLF_METHOD SLF_METHOD_CEOB").
// Fails naming the file and line of an #include that does not exist, or an include cycle.
GlResult<AssembledShader> assemble_shader(std::string_view path, const std::vector<std::string>& defines = {});

// A compiler's log with every "N:LINE(COL)" or "N:LINE:" location (Mesa's and NVIDIA's
// forms) rewritten as "shaders/<file>:LINE", using the shader's file table.
std::string describe_log(std::string_view log, const AssembledShader& shader);

} // namespace slf::gl
