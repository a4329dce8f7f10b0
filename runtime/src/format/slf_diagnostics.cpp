// SPDX-License-Identifier: Apache-2.0
// The names of the reader's numbered diagnostics (slf_diagnostics.h): stable ids and names,
// each with a broken fixture in tests/runtime/format/slf_info_test.cpp.
#include "slf/format/slf_diagnostics.h"

namespace slf {

std::string_view diag_name(Diag d) {
  switch (d) {
  case Diag::io_error: return "io-error";
  case Diag::truncated_header: return "truncated-header";
  case Diag::bad_magic: return "bad-magic";
  case Diag::unsupported_version: return "unsupported-version";
  case Diag::bad_header_size: return "bad-header-size";
  case Diag::table_out_of_bounds: return "table-out-of-bounds";
  case Diag::header_checksum: return "header-checksum";
  case Diag::header_reserved: return "header-reserved";
  case Diag::unknown_required_feature: return "unknown-required-feature";
  case Diag::file_size_mismatch: return "file-size-mismatch";
  case Diag::section_reserved: return "section-reserved";
  case Diag::bad_compression: return "bad-compression";
  case Diag::section_misaligned: return "section-misaligned";
  case Diag::section_out_of_bounds: return "section-out-of-bounds";
  case Diag::section_overlap: return "section-overlap";
  case Diag::nonzero_padding: return "nonzero-padding";
  case Diag::bad_section_id: return "bad-section-id";
  case Diag::duplicate_section: return "duplicate-section";
  case Diag::section_checksum: return "section-checksum";
  case Diag::section_too_large: return "section-too-large";
  case Diag::decompression_failed: return "decompression-failed";
  case Diag::missing_section: return "missing-section";
  case Diag::unexpected_section: return "unexpected-section";
  case Diag::bad_section_size: return "bad-section-size";
  case Diag::bad_object_info: return "bad-object-info";
  case Diag::bad_plane_info: return "bad-plane-info";
  case Diag::bad_coefficient_counts: return "bad-coefficient-counts";
  case Diag::bad_lod_table: return "bad-lod-table";
  case Diag::invalid_plane: return "invalid-plane";
  case Diag::limit_exceeded: return "limit-exceeded";
  case Diag::bad_sample_lookup: return "bad-sample-lookup";
  }
  return "unknown";
}

} // namespace slf
