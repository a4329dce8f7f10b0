// SPDX-License-Identifier: Apache-2.0
// How the GL runtime reports failure: a value or a message that names what failed and where
// ("shaders/decode/ceob.glsl:12: error: ...", "scene.slf: object 'Floor': plane Y: 2100
// dictionary layers exceed GL_MAX_ARRAY_TEXTURE_LAYERS = 2048"). Never throws; a caller that
// gets an error falls back (an object without its SLF draws its glTF material).
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace slf::gl {

template <class T>
class [[nodiscard]] GlResult {
public:
  GlResult(T value) : v_(std::move(value)) {}
  static GlResult failure(std::string message) { return GlResult(Failure{std::move(message)}); }

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { assert(ok()); return std::get<0>(v_); }
  const T& value() const& { assert(ok()); return std::get<0>(v_); }
  T&& value() && { assert(ok()); return std::get<0>(std::move(v_)); }
  const std::string& error() const { assert(!ok()); return std::get<1>(v_).message; }

private:
  struct Failure {
    std::string message;
  };
  explicit GlResult(Failure f) : v_(std::move(f)) {}
  std::variant<T, Failure> v_;
};

} // namespace slf::gl
