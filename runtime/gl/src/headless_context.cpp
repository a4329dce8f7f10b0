// SPDX-License-Identifier: Apache-2.0
#include "slf/gl/headless_context.h"

#include <cstring>
#include <vector>

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <fmt/format.h>

namespace slf::gl {

struct HeadlessContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  ~Impl() {
    if (display != EGL_NO_DISPLAY) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
      eglTerminate(display);
    }
  }
};

HeadlessContext::HeadlessContext() : impl_(std::make_unique<Impl>()) {}
HeadlessContext::HeadlessContext(HeadlessContext&&) noexcept = default;
HeadlessContext& HeadlessContext::operator=(HeadlessContext&&) noexcept = default;
HeadlessContext::~HeadlessContext() = default;

void HeadlessContext::make_current() const {
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context);
}

namespace {

bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// The displays to try, most specific first: Mesa surfaceless, then each EGL device.
std::vector<std::pair<EGLDisplay, std::string>> candidate_displays() {
  std::vector<std::pair<EGLDisplay, std::string>> out;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) out.emplace_back(d, "EGL surfaceless");
  }
  if (has_extension(client, "EGL_EXT_device_enumeration") && has_extension(client, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (eglQueryDevicesEXT(16, devices, &count))
      for (EGLint i = 0; i < count; ++i) {
        EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (d != EGL_NO_DISPLAY) out.emplace_back(d, fmt::format("EGL device {}", i));
      }
  }
  return out;
}

} // namespace

GlResult<HeadlessContext> HeadlessContext::create() {
  std::string why = "no EGL platform for headless rendering (needs EGL_MESA_platform_surfaceless or EGL_EXT_platform_device)";
  for (const auto& [display, platform] : candidate_displays()) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) {
      why = fmt::format("{}: eglInitialize failed (0x{:x})", platform, eglGetError());
      continue;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      why = fmt::format("{}: no desktop OpenGL API (0x{:x})", platform, eglGetError());
      eglTerminate(display);
      continue;
    }
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    // EGL_KHR_no_config_context: no config, no surface; FBOs only.
    EGLContext context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (context == EGL_NO_CONTEXT) {
      why = fmt::format("{}: no OpenGL 4.5 core context (0x{:x})", platform, eglGetError());
      eglTerminate(display);
      continue;
    }
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      why = fmt::format("{}: cannot make the context current (0x{:x})", platform, eglGetError());
      eglDestroyContext(display, context);
      eglTerminate(display);
      continue;
    }
    HeadlessContext out;
    out.impl_->display = display;
    out.impl_->context = context;
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    out.description_ = fmt::format("{}, {}, {}", platform, renderer ? renderer : "?", version ? version : "?");
    return out;
  }
  return GlResult<HeadlessContext>::failure(why);
}

} // namespace slf::gl
