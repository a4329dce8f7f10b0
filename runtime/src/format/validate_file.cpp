// SPDX-License-Identifier: Apache-2.0
// validate_file (slf_reader.h): every problem of a file at once, not only the first: the
// container, every section's checksum and decompression, then every object.
#include "slf/format/slf_reader.h"

#include "reader_detail.h"

namespace slf {

using namespace format;
using detail::is_known_section;

std::vector<Error> validate_file(const SlfFile& file) {
  std::vector<Error> errors;
  std::vector<bool> object_bad(file.header().object_count, false);
  for (std::size_t i = 0; i < file.sections().size(); ++i) {
    const SectionEntry& e = file.sections()[i];
    std::optional<Error> problem;
    if (e.compression == Compression::none) {
      if (auto view = file.section(i); !view) problem = view.error();
    } else if (auto data = file.section_data(i); !data) {
      problem = data.error();
    }
    if (problem) {
      errors.push_back(std::move(*problem));
      if (is_known_section(e.type)) object_bad[e.object] = true;
    }
  }
  for (std::uint32_t o = 0; o < file.header().object_count; ++o) {
    if (object_bad[o]) continue;
    auto object = load_object(file, o);
    if (!object) errors.push_back(object.error());
  }
  return errors;
}

std::vector<Error> validate_file(const std::filesystem::path& path, const ReadOptions& options) {
  auto file = SlfFile::open(path, options);
  if (!file) return {file.error()};
  return validate_file(file.value());
}

} // namespace slf
