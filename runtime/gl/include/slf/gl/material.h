// SPDX-License-Identifier: Apache-2.0
// The programs of the SLF material (shaders/slf_material.*), one per method (the method is a
// compile-time choice of the decode includes), the shared SH normalisation table, and the
// display pass. Built lazily on first use, in the GL context current at that time; an engine
// that draws its own materials uses the same decode includes (docs/runtime.md) and only needs
// bind_sh_table() for SH.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "slf/core/method.h"
#include "slf/gl/program.h"

namespace slf::gl {

class MaterialLibrary {
public:
  MaterialLibrary() = default;
  MaterialLibrary(const MaterialLibrary&) = delete;
  MaterialLibrary& operator=(const MaterialLibrary&) = delete;
  ~MaterialLibrary();

  // The material program for objects encoded with `method`; the fallback (glTF material only)
  // uses any of them with slf_has_slf = false (material(Method::cpca) is the quickest to build).
  GlResult<const Program*> material(Method method);
  // The test harness of shaders/test/decode_test.comp for `method`.
  GlResult<const Program*> decode_test(Method method);
  // Linear radiance texture -> sRGB on screen (display.vert/.frag).
  GlResult<const Program*> display();
  // Binds K_l^m (SlfSh, slf_layout.h SLF_UBO_SH); every SH decode needs it.
  void bind_sh_table();

private:
  std::array<std::optional<Program>, kMethodCount> materials_, tests_;
  std::optional<Program> display_;
  unsigned sh_table_ = 0;
};

// The #defines that select `method` in the decode includes: {"SLF_METHOD SLF_METHOD_CEOB"}.
std::vector<std::string> method_defines(Method method);

} // namespace slf::gl
