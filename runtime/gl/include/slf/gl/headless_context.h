// SPDX-License-Identifier: Apache-2.0
// An OpenGL 4.5 core context with no window and no display, through EGL: Mesa's surfaceless
// platform (EGL_MESA_platform_surfaceless) or, failing that, the device platform
// (EGL_EXT_platform_device: a GPU server with no X). For tests, headless screenshots and
// benchmarks; an engine brings its own context. Renders into framebuffer objects only.
#pragma once

#include <memory>
#include <string>

#include "slf/gl/gl_result.h"

namespace slf::gl {

class HeadlessContext {
public:
  // Creates the context and makes it current on the calling thread. Fails with a message that
  // says what EGL refused (no EGL display, no 4.5 core context, ...).
  static GlResult<HeadlessContext> create();
  HeadlessContext(HeadlessContext&&) noexcept;
  HeadlessContext& operator=(HeadlessContext&&) noexcept;
  ~HeadlessContext();
  void make_current() const;
  const std::string& description() const { return description_; } // platform, renderer, version

private:
  struct Impl;
  HeadlessContext();
  std::unique_ptr<Impl> impl_;
  std::string description_;
};

} // namespace slf::gl
