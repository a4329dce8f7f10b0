// SPDX-License-Identifier: Apache-2.0
// How the cooker library's entry points fail (cook_scene, render_scene, evaluate): a kind that
// the tools map to their exit code (slf/tool/tool.h uses the same numbers), and the parts of
// the message, so no caller ever classifies an error by matching its text.
#pragma once

#include <stdexcept>
#include <string>

namespace slf::cook {

// What went wrong, for the exit code (docs/cook.md): the scene or a file it names is bad,
// the settings are, or a file could not be read or written.
enum class CookErrorKind { invalid_input = 1, invalid_arguments = 2, io = 3, internal = 4 };

// Every failure of the cooker's entry points, with the parts of "<file>: <where>: <what>":
// file is the scene, the config or the output it concerns; where the element or setting
// ("object 'Floor'", "objects.Floor.resolution"), empty when the whole file is meant.
class CookError : public std::runtime_error {
public:
  CookError(CookErrorKind kind, std::string file, std::string where, std::string what);
  CookErrorKind kind() const { return kind_; }
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& what_only() const { return what_; }

private:
  CookErrorKind kind_;
  std::string file_, where_, what_;
};

} // namespace slf::cook
