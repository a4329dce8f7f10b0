// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/common/cook_error.h"

namespace slf::cook {
namespace {

// "<file>: <where>: <what>", leaving out the empty parts.
std::string compose(const std::string& file, const std::string& where, const std::string& what) {
  std::string s = file;
  for (const std::string* part : {&where, &what})
    if (!part->empty()) s += (s.empty() ? "" : ": ") + *part;
  return s;
}

} // namespace

CookError::CookError(CookErrorKind kind, std::string file, std::string where, std::string what)
    : std::runtime_error(compose(file, where, what)), kind_(kind), file_(std::move(file)), where_(std::move(where)),
      what_(std::move(what)) {}

} // namespace slf::cook
