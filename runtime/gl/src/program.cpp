// SPDX-License-Identifier: Apache-2.0
#include "slf/gl/program.h"

#include <fmt/format.h>

#include "slf/gl/shader_library.h"

namespace slf::gl {

Program& Program::operator=(Program&& o) noexcept {
  if (this != &o) {
    if (id_ != 0) glDeleteProgram(id_);
    id_ = o.id_;
    o.id_ = 0;
  }
  return *this;
}

Program::~Program() {
  if (id_ != 0) glDeleteProgram(id_);
}

GlResult<Program> build_program(const std::vector<ShaderStage>& stages, const std::vector<std::string>& defines) {
  Program program(glCreateProgram());
  std::vector<GLuint> shaders;
  const auto cleanup = [&] {
    for (GLuint s : shaders) glDeleteShader(s);
  };
  for (const ShaderStage& stage : stages) {
    auto assembled = assemble_shader(stage.path, defines);
    if (!assembled) {
      cleanup();
      return GlResult<Program>::failure(assembled.error());
    }
    const GLuint shader = glCreateShader(stage.type);
    shaders.push_back(shader);
    const char* text = assembled.value().source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
      GLint length = 0;
      glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
      std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
      glGetShaderInfoLog(shader, length, nullptr, log.data());
      cleanup();
      return GlResult<Program>::failure(
          fmt::format("shaders/{}: does not compile{}:\n{}", stage.path,
                      defines.empty() ? std::string() : fmt::format(" (with {})", fmt::join(defines, ", ")),
                      describe_log(log.c_str(), assembled.value())));
    }
    glAttachShader(program.id(), shader);
  }
  glLinkProgram(program.id());
  cleanup();
  GLint ok = GL_FALSE;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program.id(), length, nullptr, log.data());
    std::string names;
    for (const ShaderStage& s : stages) names += (names.empty() ? "" : " + ") + s.path;
    return GlResult<Program>::failure(fmt::format("shaders {}: do not link:\n{}", names, log.c_str()));
  }
  return program;
}

GlResult<std::string> check_context() {
  const int version = epoxy_gl_version();
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* text = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const std::string what = fmt::format("{} / {}", renderer ? renderer : "?", text ? text : "?");
  if (version < 45)
    return GlResult<std::string>::failure(
        fmt::format("OpenGL {}.{} context ({}): the SLF runtime needs OpenGL 4.5 core", version / 10, version % 10, what));
  return what;
}

} // namespace slf::gl
