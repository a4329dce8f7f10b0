// SPDX-License-Identifier: Apache-2.0
// The numbered diagnostics of the .slf reader and of `slf-info --validate` (STYLE 7). An id
// never changes meaning and is never reused; new kinds of problems get new ids. Each id has a
// deliberately broken fixture and its expected output in tests/runtime/format/, and a row in
// docs/format.md. Error::code (result.h) holds the id.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace slf {

enum class Diag : std::uint16_t {
  io_error = 1,                  // the file cannot be opened, sized, mapped or read
  truncated_header = 2,          // shorter than the fixed header
  bad_magic = 3,                 // not an .slf file
  unsupported_version = 4,       // major version this reader does not know
  bad_header_size = 5,           // header_size below the fixed header, unaligned, or past EOF
  table_out_of_bounds = 6,       // the section table does not fit in the file
  header_checksum = 7,           // header + section table checksum mismatch
  header_reserved = 8,           // a reserved header field is not zero
  unknown_required_feature = 9,  // a required-feature bit this reader does not implement
  file_size_mismatch = 10,       // header file_size differs from the actual size
  section_reserved = 11,         // a reserved section-table field is not zero
  bad_compression = 12,          // unknown compression, zstd without its feature bit, or sizes that disagree
  section_misaligned = 13,       // section offset not a multiple of 16
  section_out_of_bounds = 14,    // section extends past the end of the file
  section_overlap = 15,          // section overlaps the header, the table or the previous section
  nonzero_padding = 16,          // a padding byte between sections is not zero
  bad_section_id = 17,           // object or plane id out of range or wrong for the section type
  duplicate_section = 18,        // two sections with the same type, object and plane
  section_checksum = 19,         // stored bytes do not match the section checksum
  section_too_large = 20,        // declared uncompressed size over the reader's limit
  decompression_failed = 21,     // zstd data invalid or not exactly the declared size
  missing_section = 22,          // a section the object or plane needs is absent
  unexpected_section = 23,       // a section the plane's description rules out is present
  bad_section_size = 24,         // section size differs from the size its description implies
  bad_object_info = 25,          // object record invalid (placement kind, name, NaN peak...)
  bad_plane_info = 26,           // plane record invalid (method, resolution, counts, NaN metrics...)
  bad_coefficient_counts = 27,   // per-HRDF counts disagree with the plane record
  bad_lod_table = 28,            // LOD layer starts disagree with the coefficient counts
  invalid_plane = 29,            // the rebuilt EncodedPlane fails slf::validate()
  limit_exceeded = 30,           // decoding would need more memory than the reader's limit
  bad_sample_lookup = 31,        // sample lookup names an HRDF >= n, or cannot apply (planes' n differ, n too large, no entries)
};
inline constexpr std::uint16_t kDiagCount = 31; // ids run 1..kDiagCount

// "SLF007".
inline std::string diag_code(std::uint16_t id) {
  std::string s = "SLF000";
  s[3] = static_cast<char>('0' + id / 100 % 10);
  s[4] = static_cast<char>('0' + id / 10 % 10);
  s[5] = static_cast<char>('0' + id % 10);
  return s;
}
inline std::string diag_code(Diag d) { return diag_code(static_cast<std::uint16_t>(d)); }

// Short stable name, e.g. "header-checksum" (used in --json output and docs).
std::string_view diag_name(Diag d);

} // namespace slf
