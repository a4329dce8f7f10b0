// SPDX-License-Identifier: Apache-2.0
// What the GL tests share: one headless OpenGL 4.5 core context for the whole test program
// (EGL surfaceless on Mesa's llvmpipe in CI, a GPU elsewhere). A test may skip only where no
// 4.5 context can be made at all, and says why (scripts/check-skips then fails CI, whose
// install-deps installs Mesa).
#pragma once

#include <gtest/gtest.h>

#include "slf/gl/headless_context.h"

namespace slf::gl::testing {

inline GlResult<HeadlessContext>& context_result() {
  static GlResult<HeadlessContext> result = HeadlessContext::create();
  return result;
}

inline HeadlessContext* shared_context() {
  GlResult<HeadlessContext>& r = context_result();
  if (!r) return nullptr;
  r.value().make_current();
  return &r.value();
}

#define SLF_REQUIRE_GL()                                                                                 \
  do {                                                                                                   \
    if (::slf::gl::testing::shared_context() == nullptr)                                                 \
      GTEST_SKIP() << "no OpenGL 4.5 core context: " << ::slf::gl::testing::context_result().error();    \
  } while (0)

} // namespace slf::gl::testing
