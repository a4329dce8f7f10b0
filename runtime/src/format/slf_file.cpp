// SPDX-License-Identifier: Apache-2.0
// The .slf container (slf_reader.h, docs/format.md): mapping the file, the header and the
// section table, and each section's bytes. Order of checks: everything that decides where
// later bytes are (header size, table bounds) before the header checksum, then the checksum,
// then the meaning of the checksummed fields; sections are bounds-checked before any of their
// bytes are read, and every size is computed with overflow checks before anything is allocated.
#include "slf/format/slf_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include <fmt/format.h>
#include <zstd.h>

#if defined(__unix__) || defined(__APPLE__)
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#define SLF_HAVE_MMAP 1
#else
#include <fstream>
#endif

#include "reader_detail.h"
#include "slf/core/raw_slf.h"

namespace slf {

using namespace format;
using detail::is_known_section;
using detail::is_plane_section;
using detail::make_error;

SlfFile::SlfFile(SlfFile&&) noexcept = default;
SlfFile& SlfFile::operator=(SlfFile&&) noexcept = default;
SlfFile::~SlfFile() = default;

Error SlfFile::error(Diag id, std::string where, std::uint64_t offset, std::string what) const {
  return make_error(name_, id, std::move(where), offset, std::move(what));
}

std::string SlfFile::section_label(std::size_t i) const {
  const SectionEntry& e = sections_[i];
  const std::string_view type = section_type_name(e.type);
  if (!is_known_section(e.type)) return fmt::format("section {} (unknown type {})", i, e.type);
  if (e.plane < 3) return fmt::format("section {} (object {} plane {} {})", i, e.object, kPlaneNames[e.plane], type);
  return fmt::format("section {} (object {} {})", i, e.object, type);
}

Result<SlfFile> SlfFile::open(const std::filesystem::path& path, const ReadOptions& options) {
  SlfFile file;
  file.name_ = path.string();
  file.options_ = options;
#ifdef SLF_HAVE_MMAP
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return make_error(file.name_, Diag::io_error, "file", 0, fmt::format("cannot open: {}", std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return make_error(file.name_, Diag::io_error, "file", 0, fmt::format("cannot stat: {}", std::strerror(err)));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return make_error(file.name_, Diag::io_error, "file", 0, "not a regular file");
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size > 0) {
    void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    const int err = errno;
    ::close(fd);
    if (p == MAP_FAILED) return make_error(file.name_, Diag::io_error, "file", 0, fmt::format("cannot map: {}", std::strerror(err)));
    file.mapping_ = std::shared_ptr<const void>(p, [size](const void* q) { ::munmap(const_cast<void*>(q), size); });
    file.bytes_ = {static_cast<const std::byte*>(p), size};
  } else {
    ::close(fd);
  }
#else
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(file.name_, Diag::io_error, "file", 0, "cannot open");
  auto buffer = std::make_shared<std::vector<std::byte>>();
  in.seekg(0, std::ios::end);
  buffer->resize(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(buffer->data()), static_cast<std::streamsize>(buffer->size()));
  if (!in) return make_error(file.name_, Diag::io_error, "file", 0, "cannot read");
  file.bytes_ = *buffer;
  file.mapping_ = buffer;
#endif
  return parse(std::move(file));
}

Result<SlfFile> SlfFile::from_bytes(std::span<const std::byte> bytes, std::string name, const ReadOptions& options) {
  SlfFile file;
  file.name_ = std::move(name);
  file.options_ = options;
  file.bytes_ = bytes;
  return parse(std::move(file));
}

Result<SlfFile> SlfFile::parse(SlfFile f) {
  const std::span<const std::byte> b = f.bytes_;
  const std::uint64_t actual = b.size();
  if (actual < kHeaderSize)
    return f.error(Diag::truncated_header, "header", 0,
                   fmt::format("file is {} bytes, shorter than the {}-byte header", actual, kHeaderSize));
  if (!has_magic(b)) return f.error(Diag::bad_magic, "header", 0, "not an .slf file (bad magic)");
  const Header h = decode_header(b);
  if (h.major != kMajorVersion)
    return f.error(Diag::unsupported_version, "header", header_field::major,
                   fmt::format("format version {}.{}, this reader reads major version {}", h.major, h.minor, kMajorVersion));
  if (h.header_size < kHeaderSize || h.header_size % kAlignment != 0 || h.header_size > actual)
    return f.error(Diag::bad_header_size, "header", header_field::header_size,
                   fmt::format("header size {} (a multiple of {}, at least {}, within the {}-byte file)", h.header_size,
                               kAlignment, kHeaderSize, actual));
  // At most 2^32 - 1 entries of 48 bytes: no overflow in 64 bits.
  const std::uint64_t table_end = std::uint64_t{h.header_size} + std::uint64_t{h.section_count} * kSectionEntrySize;
  if (table_end > actual)
    return f.error(Diag::table_out_of_bounds, "header", header_field::section_count,
                   fmt::format("section table of {} entries ends at byte {}, past the end of the {}-byte file",
                               h.section_count, table_end, actual));
  const std::uint64_t computed = header_checksum(b.first(static_cast<std::size_t>(table_end)));
  if (computed != h.checksum)
    return f.error(Diag::header_checksum, "header", header_field::checksum,
                   fmt::format("header checksum mismatch (stored {:#018x}, computed {:#018x})", h.checksum, computed));
  if (h.reserved != 0)
    return f.error(Diag::header_reserved, "header", header_field::reserved,
                   fmt::format("reserved field is {:#x}, must be 0", h.reserved));
  if (const std::uint64_t unknown = h.required_features & ~kKnownRequiredFeatures; unknown != 0)
    return f.error(Diag::unknown_required_feature, "header", header_field::required_features,
                   fmt::format("unknown required feature bits {:#x}", unknown));
  if (h.file_size != actual)
    return f.error(Diag::file_size_mismatch, "header", header_field::file_size,
                   fmt::format("header says {} bytes, the file has {}", h.file_size, actual));
  // Every object needs its own object info section: this bounds per-object work by the table.
  if (h.object_count > h.section_count)
    return f.error(Diag::missing_section, "header", header_field::object_count,
                   fmt::format("{} objects but only {} sections", h.object_count, h.section_count));
  f.header_ = h;

  f.sections_.reserve(h.section_count);
  std::uint64_t previous_end = table_end; // bytes [previous_end, next offset) are padding
  auto check_padding = [&](std::uint64_t from, std::uint64_t to, const std::string& before) -> std::optional<Error> {
    for (std::uint64_t at = from; at < to; ++at)
      if (b[at] != std::byte{0})
        return f.error(Diag::nonzero_padding, "padding " + before, at,
                       fmt::format("padding byte is {:#04x}, must be 0", static_cast<unsigned>(b[at])));
    return std::nullopt;
  };
  for (std::uint32_t i = 0; i < h.section_count; ++i) {
    const std::uint64_t base = std::uint64_t{h.header_size} + std::uint64_t{i} * kSectionEntrySize;
    const SectionEntry e = decode_section_entry(b.subspan(static_cast<std::size_t>(base), kSectionEntrySize));
    const std::string where = fmt::format("section table entry {}", i);
    if (e.reserved0 != 0 || e.reserved1 != 0)
      return f.error(Diag::section_reserved, where, base + (e.reserved0 != 0 ? entry_field::reserved0 : entry_field::reserved1),
                     "reserved field is not 0");
    const auto compression = static_cast<std::uint8_t>(e.compression);
    if (compression > static_cast<std::uint8_t>(Compression::zstd))
      return f.error(Diag::bad_compression, where, base + entry_field::compression,
                     fmt::format("unknown compression {}", compression));
    if (e.compression == Compression::zstd && (h.required_features & kFeatureZstd) == 0)
      return f.error(Diag::bad_compression, where, base + entry_field::compression,
                     "zstd section in a file without the zstd required-feature bit");
    if (e.compression == Compression::none && e.stored_size != e.size)
      return f.error(Diag::bad_compression, where, base + entry_field::size,
                     fmt::format("uncompressed section stores {} bytes but declares {}", e.stored_size, e.size));
    if (e.offset % kAlignment != 0)
      return f.error(Diag::section_misaligned, where, base + entry_field::offset,
                     fmt::format("offset {} is not a multiple of {}", e.offset, kAlignment));
    if (e.offset > actual || e.stored_size > actual - e.offset)
      return f.error(Diag::section_out_of_bounds, where, base + entry_field::offset,
                     fmt::format("bytes [{}, {}+{}) extend past the end of the {}-byte file", e.offset, e.offset,
                                 e.stored_size, actual));
    if (e.offset < previous_end)
      return f.error(Diag::section_overlap, where, base + entry_field::offset,
                     fmt::format("starts at byte {}, before the end of {} at byte {}", e.offset,
                                 i == 0 ? std::string("the section table") : fmt::format("section {}", i - 1), previous_end));
    if (auto pad = check_padding(previous_end, e.offset, fmt::format("before section {}", i))) return *pad;
    if (is_known_section(e.type)) {
      if (e.object >= h.object_count)
        return f.error(Diag::bad_section_id, where, base + entry_field::object,
                       fmt::format("object {} >= object count {}", e.object, h.object_count));
      const bool plane_level = is_plane_section(e.type);
      if (plane_level ? e.plane >= 3 : e.plane != kNoPlane)
        return f.error(Diag::bad_section_id, where, base + entry_field::plane,
                       fmt::format("plane {} for a {} section (expected {})", e.plane, section_type_name(e.type),
                                   plane_level ? "0, 1 or 2" : "255: none"));
    }
    previous_end = e.offset + e.stored_size;
    f.sections_.push_back(e);
  }
  if (auto pad = check_padding(previous_end, actual, "after the last section")) return *pad;

  // Sorted index of the known sections; equal neighbours are duplicates.
  for (std::size_t i = 0; i < f.sections_.size(); ++i)
    if (is_known_section(f.sections_[i].type)) f.by_key_.push_back(i);
  auto key = [&](std::size_t i) {
    const SectionEntry& e = f.sections_[i];
    return std::make_tuple(e.object, e.plane, e.type);
  };
  std::stable_sort(f.by_key_.begin(), f.by_key_.end(), [&](std::size_t a, std::size_t c) { return key(a) < key(c); });
  for (std::size_t j = 1; j < f.by_key_.size(); ++j)
    if (key(f.by_key_[j - 1]) == key(f.by_key_[j])) {
      const std::size_t later = std::max(f.by_key_[j - 1], f.by_key_[j]);
      return f.error(Diag::duplicate_section, fmt::format("section table entry {}", later),
                     std::uint64_t{h.header_size} + later * kSectionEntrySize,
                     fmt::format("same type, object and plane as section {}", std::min(f.by_key_[j - 1], f.by_key_[j])));
    }
  return f;
}

std::optional<std::size_t> SlfFile::find(SectionType type, std::uint32_t object, std::uint8_t plane) const {
  const auto want = std::make_tuple(object, plane, static_cast<std::uint32_t>(type));
  auto it = std::lower_bound(by_key_.begin(), by_key_.end(), want, [&](std::size_t i, const auto& k) {
    const SectionEntry& e = sections_[i];
    return std::make_tuple(e.object, e.plane, e.type) < k;
  });
  if (it == by_key_.end()) return std::nullopt;
  const SectionEntry& e = sections_[*it];
  if (std::make_tuple(e.object, e.plane, e.type) != want) return std::nullopt;
  return *it;
}

std::span<const std::size_t> SlfFile::known_sections_of(std::uint32_t object) const {
  auto object_of = [&](std::size_t i) { return sections_[i].object; };
  const auto first = std::partition_point(by_key_.begin(), by_key_.end(), [&](std::size_t i) { return object_of(i) < object; });
  const auto last = std::partition_point(first, by_key_.end(), [&](std::size_t i) { return object_of(i) <= object; });
  return {by_key_.data() + (first - by_key_.begin()), static_cast<std::size_t>(last - first)};
}

Result<std::span<const std::byte>> SlfFile::section(std::size_t i) const {
  const SectionEntry& e = sections_[i];
  if (e.compression != Compression::none)
    return error(Diag::bad_compression, section_label(i), e.offset, "section is zstd-compressed: no zero-copy view");
  const std::span<const std::byte> view = bytes_.subspan(static_cast<std::size_t>(e.offset), static_cast<std::size_t>(e.stored_size));
  if (options_.verify_checksums) {
    const std::uint64_t computed = checksum(view);
    if (computed != e.checksum)
      return error(Diag::section_checksum, section_label(i), e.offset,
                   fmt::format("checksum mismatch (stored {:#018x}, computed {:#018x})", e.checksum, computed));
  }
  return view;
}

Result<std::vector<std::byte>> SlfFile::section_data(std::size_t i) const {
  const SectionEntry& e = sections_[i];
  if (e.compression == Compression::none) {
    auto view = section(i);
    if (!view) return view.error();
    return std::vector<std::byte>(view.value().begin(), view.value().end());
  }
  const std::span<const std::byte> stored =
      bytes_.subspan(static_cast<std::size_t>(e.offset), static_cast<std::size_t>(e.stored_size));
  if (options_.verify_checksums) {
    const std::uint64_t computed = checksum(stored);
    if (computed != e.checksum)
      return error(Diag::section_checksum, section_label(i), e.offset,
                   fmt::format("checksum mismatch (stored {:#018x}, computed {:#018x})", e.checksum, computed));
  }
  if (e.size > options_.max_section_bytes)
    return error(Diag::section_too_large, section_label(i), e.offset,
                 fmt::format("declares {} uncompressed bytes, over the reader's limit of {}", e.size,
                             options_.max_section_bytes));
  // One frame, its header declaring exactly `size` bytes, spanning exactly the stored bytes;
  // decompression into a buffer of exactly `size` bytes then cannot write more.
  const unsigned long long content = ZSTD_getFrameContentSize(stored.data(), stored.size());
  if (content == ZSTD_CONTENTSIZE_ERROR || content == ZSTD_CONTENTSIZE_UNKNOWN)
    return error(Diag::decompression_failed, section_label(i), e.offset, "not a zstd frame with a content size");
  if (content != e.size)
    return error(Diag::decompression_failed, section_label(i), e.offset,
                 fmt::format("zstd frame holds {} bytes, the section declares {}", content, e.size));
  const std::size_t frame = ZSTD_findFrameCompressedSize(stored.data(), stored.size());
  if (ZSTD_isError(frame) || frame != stored.size())
    return error(Diag::decompression_failed, section_label(i), e.offset, "zstd data is not exactly one frame");
  std::vector<std::byte> out(static_cast<std::size_t>(e.size));
  const std::size_t got = ZSTD_decompress(out.data(), out.size(), stored.data(), stored.size());
  if (ZSTD_isError(got))
    return error(Diag::decompression_failed, section_label(i), e.offset,
                 fmt::format("zstd: {}", ZSTD_getErrorName(got)));
  if (got != e.size)
    return error(Diag::decompression_failed, section_label(i), e.offset,
                 fmt::format("zstd frame decompressed to {} bytes, the section declares {}", got, e.size));
  return out;
}

} // namespace slf
