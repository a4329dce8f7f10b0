// SPDX-License-Identifier: Apache-2.0
#include "slf/gl/material.h"

#include <cmath>
#include <numbers>

#include <epoxy/gl.h>
#include <fmt/format.h>

#include "slf_layout.h"

namespace slf::gl {
namespace {

GlResult<const Program*> cached(std::optional<Program>& slot, const std::vector<ShaderStage>& stages,
                                const std::vector<std::string>& defines) {
  if (!slot) {
    auto built = build_program(stages, defines);
    if (!built) return GlResult<const Program*>::failure(built.error());
    slot = std::move(built).value();
  }
  return &*slot;
}

} // namespace

std::vector<std::string> method_defines(Method method) {
  static constexpr const char* names[] = {"SLF_METHOD_CEOB", "SLF_METHOD_CPCA", "SLF_METHOD_SH", "SLF_METHOD_KSVD"};
  return {fmt::format("SLF_METHOD {}", names[static_cast<int>(method)])};
}

MaterialLibrary::~MaterialLibrary() {
  if (sh_table_ != 0) glDeleteBuffers(1, &sh_table_);
}

GlResult<const Program*> MaterialLibrary::material(Method method) {
  return cached(materials_[static_cast<std::size_t>(method)],
                {{GL_VERTEX_SHADER, "slf_material.vert"}, {GL_FRAGMENT_SHADER, "slf_material.frag"}}, method_defines(method));
}

GlResult<const Program*> MaterialLibrary::decode_test(Method method) {
  return cached(tests_[static_cast<std::size_t>(method)], {{GL_COMPUTE_SHADER, "test/decode_test.comp"}},
                method_defines(method));
}

GlResult<const Program*> MaterialLibrary::display() {
  return cached(display_, {{GL_VERTEX_SHADER, "display.vert"}, {GL_FRAGMENT_SHADER, "display.frag"}}, {});
}

void MaterialLibrary::bind_sh_table() {
  if (sh_table_ == 0) {
    // K_l^m = sqrt((2l + 1) / (4 pi) (l - m)! / (l + m)!), as runtime/src/math/sh_basis.cpp.
    float k[(SLF_SH_MAX_BAND + 1) * 16] = {};
    for (int l = 0; l <= SLF_SH_MAX_BAND; ++l)
      for (int m = 0; m <= l; ++m) {
        double ratio = 1.0;
        for (int i = l - m + 1; i <= l + m; ++i) ratio /= static_cast<double>(i);
        k[l * 16 + m] = static_cast<float>(std::sqrt((2.0 * l + 1.0) / (4.0 * std::numbers::pi) * ratio));
      }
    glCreateBuffers(1, &sh_table_);
    glNamedBufferStorage(sh_table_, sizeof(k), k, 0);
  }
  glBindBufferBase(GL_UNIFORM_BUFFER, SLF_UBO_SH, sh_table_);
}

} // namespace slf::gl
