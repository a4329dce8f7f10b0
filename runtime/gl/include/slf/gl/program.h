// SPDX-License-Identifier: Apache-2.0
// Compiling and linking the embedded shaders (shader_library.h) into GL programs. Requires a
// current OpenGL 4.5 core context on the calling thread. A compile error names the shader
// file and line ("shaders/decode/ceob.glsl:12: ..."), never a crash.
#pragma once

#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "slf/gl/gl_result.h"

namespace slf::gl {

struct ShaderStage {
  GLenum type;      // GL_VERTEX_SHADER, GL_FRAGMENT_SHADER, GL_COMPUTE_SHADER
  std::string path; // an entry point of shaders/
};

// A linked program (owning; 0 when empty or moved from).
class Program {
public:
  Program() = default;
  explicit Program(GLuint id) : id_(id) {}
  Program(Program&& o) noexcept : id_(o.id_) { o.id_ = 0; }
  Program& operator=(Program&& o) noexcept;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  ~Program();
  GLuint id() const { return id_; }
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

private:
  GLuint id_ = 0;
};

GlResult<Program> build_program(const std::vector<ShaderStage>& stages, const std::vector<std::string>& defines = {});

// What the current context is: "NVIDIA H100 ... / 4.5.0 NVIDIA ..." or "llvmpipe ... / 4.5 (Core
// Profile) Mesa ...". An error when it is below OpenGL 4.5 or lacks what the runtime needs.
GlResult<std::string> check_context();

} // namespace slf::gl
