// SPDX-License-Identifier: Apache-2.0
// What the reader's files share (slf_file.cpp: the container; object_loader.cpp: objects;
// validate_file.cpp: every check at once). Not installed: the reader's private toolkit.
#pragma once

#include <cstdint>
#include <string>

#include "slf/format/slf_format.h"
#include "slf/format/slf_reader.h"

namespace slf::detail {

inline Error make_error(const std::string& file, Diag id, std::string where, std::uint64_t offset, std::string what) {
  return Error{static_cast<std::uint16_t>(id), file, std::move(where), offset, std::move(what)};
}

inline bool is_known_section(std::uint32_t type) { return type >= 1 && type <= format::kSectionTypeMax; }

inline bool is_plane_section(std::uint32_t type) { return is_known_section(type) && !format::is_object_section(type); }

} // namespace slf::detail
