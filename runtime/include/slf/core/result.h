// SPDX-License-Identifier: Apache-2.0
// Result<T> and Status: how the runtime reports failure on untrusted input without throwing.
// The .slf reader (slf_reader.h) returns them; a failure carries a located Error whose
// message names the file, the place in it and the byte offset, e.g.
//   "scene.slf: section 3 (object 0 plane Y coefficient values) at byte 4096: checksum mismatch".
//
// Plain value types: no allocation beyond the message strings, safe to copy and to move
// between threads. Accessing value() of a failed Result (or error() of a successful one) is a
// precondition violation (asserted in debug builds), never an exception.
#pragma once

#include <cassert>
#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace slf {

struct Error {
  std::uint16_t code = 0;   // a stable diagnostic id (slf_diagnostics.h); 0 if none applies
  std::string file;         // the file (or buffer) name as given to the reader
  std::string where;        // "header", "section table entry 3", "section 3 (object 0 plane Y ...)"
  std::uint64_t offset = 0; // absolute byte offset in the file of the offending data
  std::string what;         // what is wrong, with the values involved

  // "file: where at byte offset: what".
  std::string message() const {
    return file + ": " + where + " at byte " + std::to_string(offset) + ": " + what;
  }
};

template <class T>
class [[nodiscard]] Result {
public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { assert(ok()); return std::get<0>(v_); }
  const T& value() const& { assert(ok()); return std::get<0>(v_); }
  T&& value() && { assert(ok()); return std::get<0>(std::move(v_)); }
  const Error& error() const { assert(!ok()); return std::get<1>(v_); }

private:
  std::variant<T, Error> v_;
};

// Success, or an Error.
class [[nodiscard]] Status {
public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), failed_(true) {}

  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const Error& error() const { assert(failed_); return error_; }

private:
  Error error_;
  bool failed_ = false;
};

} // namespace slf
