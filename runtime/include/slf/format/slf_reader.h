// SPDX-License-Identifier: Apache-2.0
// Reading .slf files (docs/format.md): a memory-mapped file with zero-copy section views for
// a streamer, and load_asset() for the whole in-memory SlfAsset.
//
// Safe on untrusted input: nothing here throws (allocation failure aside, which terminates as
// usual), reads outside the file, or trusts a count, offset or size before checking it. Every
// failure is an Error (result.h) with a numbered diagnostic (slf_diagnostics.h) naming the
// file, the section and the byte offset.
//
// Threading: an SlfFile is immutable after open(); any number of threads may call its const
// functions and load_* concurrently.
//
// Mapping caveat (POSIX): the file is mapped read-only and private. Replacing it (the
// writer's rename) leaves the mapping intact; truncating it in place while it is open makes
// reads fault with SIGBUS, as with any mapped file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "slf/core/result.h"
#include "slf/format/slf_asset.h"
#include "slf/format/slf_diagnostics.h"
#include "slf/format/slf_format.h"

namespace slf {

struct ReadOptions {
  // Largest decompressed size accepted for one section (defeats zstd bombs).
  std::uint64_t max_section_bytes = std::uint64_t{1} << 30;
  // Largest in-memory size of one decoded object (its three EncodedPlanes), estimated from the
  // plane records before anything is allocated (defeats huge counts over tiny sections).
  std::uint64_t max_object_bytes = std::uint64_t{4} << 30;
  // Verify XXH3 checksums when a section is read. Only for trusted data or fuzzing (where
  // checksums would hide everything behind them); the structure is validated either way.
  bool verify_checksums = true;
};

class SlfFile {
public:
  // Maps `path` and validates the header and the section table: magic, version, features,
  // header checksum, file size, object count (at most one per section), and for every section alignment, bounds, ordering (no
  // overlaps), zero padding, compression and ids. Section payloads are not read yet.
  // Fails with Diag::io_error when the file cannot be opened or mapped.
  static Result<SlfFile> open(const std::filesystem::path& path, const ReadOptions& options = {});
  // The same over bytes in memory, which the caller keeps alive and unchanged for the
  // SlfFile's lifetime (no copy is made). `name` is used in messages.
  static Result<SlfFile> from_bytes(std::span<const std::byte> bytes, std::string name,
                                    const ReadOptions& options = {});

  SlfFile(SlfFile&&) noexcept;
  SlfFile& operator=(SlfFile&&) noexcept;
  SlfFile(const SlfFile&) = delete;
  SlfFile& operator=(const SlfFile&) = delete;
  ~SlfFile();

  const std::string& name() const { return name_; }
  const ReadOptions& options() const { return options_; }
  const format::Header& header() const { return header_; }
  std::span<const format::SectionEntry> sections() const { return sections_; }
  std::span<const std::byte> bytes() const { return bytes_; } // the whole file

  // "section 3 (object 0 plane Y coefficient values)".
  std::string section_label(std::size_t i) const;
  // Index of the section with this type, object and plane (format::kNoPlane for object
  // sections), if present. Unknown section types are never found.
  std::optional<std::size_t> find(format::SectionType type, std::uint32_t object, std::uint8_t plane) const;

  // Indices of the known-type sections of `object`, ordered by (plane, type).
  std::span<const std::size_t> known_sections_of(std::uint32_t object) const;

  // Zero-copy view of an uncompressed section's bytes, 16-byte aligned in the file, checksum
  // verified (unless disabled). Fails with Diag::bad_compression for a zstd section, or
  // Diag::section_checksum. The view lives as long as the SlfFile. Precondition: i < sections().size().
  Result<std::span<const std::byte>> section(std::size_t i) const;
  // A section's bytes, decompressed if needed: checksum verified on the stored bytes, then
  // exactly `size` bytes decompressed (Diag::section_too_large, Diag::decompression_failed).
  // Precondition: i < sections().size().
  Result<std::vector<std::byte>> section_data(std::size_t i) const;

private:
  SlfFile() = default;
  static Result<SlfFile> parse(SlfFile file);
  Error error(Diag id, std::string where, std::uint64_t offset, std::string what) const;

  std::string name_;
  ReadOptions options_;
  std::shared_ptr<const void> mapping_; // owns the mapping (or nothing, for from_bytes)
  std::span<const std::byte> bytes_;
  format::Header header_;
  std::vector<format::SectionEntry> sections_;
  std::vector<std::size_t> by_key_; // known sections sorted by (object, plane, type)
};

// Decodes object `object` (< header().object_count): its record and three planes, each
// rebuilt as an EncodedPlane from the rank-major sections and checked with validate().
Result<SlfObject> load_object(const SlfFile& file, std::uint32_t object);
// Every object.
Result<SlfAsset> load_asset(const SlfFile& file);
Result<SlfAsset> load_asset(const std::filesystem::path& path, const ReadOptions& options = {});

// Everything `slf-info --validate` checks, collecting every independent problem rather
// than stopping at the first: open(), then every section's checksum and decompression, then
// every object whose sections passed. Empty when the file is valid. Deterministic order.
std::vector<Error> validate_file(const std::filesystem::path& path, const ReadOptions& options = {});
std::vector<Error> validate_file(const SlfFile& file);

} // namespace slf
