// The .slf reader (slf_reader.h, docs/format.md). Order of checks: everything that decides
// where later bytes are (header size, table bounds) before the header checksum, then the
// checksum, then the meaning of the checksummed fields; sections are bounds-checked before
// any of their bytes are read, and every size is computed with overflow checks before
// anything is allocated.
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

#include "slf/core/raw_slf.h"

namespace slf {

using namespace format;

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

namespace {

Error make_error(const std::string& file, Diag id, std::string where, std::uint64_t offset, std::string what) {
  return Error{static_cast<std::uint16_t>(id), file, std::move(where), offset, std::move(what)};
}

bool is_plane_section(std::uint32_t type) { return type >= 1 && type <= kSectionTypeMax && !is_object_section(type); }

bool is_known(std::uint32_t type) { return type >= 1 && type <= kSectionTypeMax; }

} // namespace

SlfFile::SlfFile(SlfFile&&) noexcept = default;
SlfFile& SlfFile::operator=(SlfFile&&) noexcept = default;
SlfFile::~SlfFile() = default;

Error SlfFile::error(Diag id, std::string where, std::uint64_t offset, std::string what) const {
  return make_error(name_, id, std::move(where), offset, std::move(what));
}

std::string SlfFile::section_label(std::size_t i) const {
  const SectionEntry& e = sections_[i];
  const std::string_view type = section_type_name(e.type);
  if (!is_known(e.type)) return fmt::format("section {} (unknown type {})", i, e.type);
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
    if (is_known(e.type)) {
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
    if (is_known(f.sections_[i].type)) f.by_key_.push_back(i);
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

namespace {

// A section's decoded bytes: a view into the mapping when stored uncompressed, else owned.
struct Payload {
  std::vector<std::byte> owned;
  std::span<const std::byte> bytes;
  std::uint64_t offset = 0; // of the section in the file
  std::size_t index = 0;
};

Result<Payload> read_payload(const SlfFile& f, std::size_t i) {
  Payload p;
  p.offset = f.sections()[i].offset;
  p.index = i;
  if (f.sections()[i].compression == Compression::none) {
    auto view = f.section(i);
    if (!view) return view.error();
    p.bytes = view.value();
  } else {
    auto data = f.section_data(i);
    if (!data) return data.error();
    p.owned = std::move(data).value();
    p.bytes = p.owned;
  }
  return p;
}

// Saturating arithmetic for the memory estimate: an overflow is simply "too much".
std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}
std::uint64_t sat_add(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_add_overflow(a, b, &r) ? UINT64_MAX : r;
}

struct PlaneRecord {
  PlaneInfo info;
  PlaneLayout layout;
  std::size_t section = 0;
};

class ObjectLoader {
public:
  ObjectLoader(const SlfFile& f, std::uint32_t object) : f_(f), object_(object) {}

  Result<SlfObject> run() {
    SlfObject out;
    if (auto s = load_info(out); !s) return s.error();
    std::array<PlaneRecord, 3> records;
    std::uint64_t memory = 0;
    for (std::uint8_t p = 0; p < 3; ++p) {
      if (auto s = load_plane_info(p, records[p]); !s) return s.error();
      memory = sat_add(memory, estimate(records[p]));
    }
    // The sample lookup (1.1, optional): one int32 per texel or vertex once decoded.
    const auto lookup = f_.find(SectionType::sample_lookup, object_, kNoPlane);
    if (lookup) memory = sat_add(memory, sat_mul(lookup_entries(info_), sizeof(std::int32_t)));
    if (memory > f_.options().max_object_bytes)
      return make_error(f_.name(), Diag::limit_exceeded, fmt::format("object {}", object_),
                        f_.sections()[records[0].section].offset,
                 fmt::format("decoding needs about {} bytes, over the reader's limit of {}", memory,
                             f_.options().max_object_bytes));
    if (auto s = check_unexpected(records); !s) return s.error();
    for (std::uint8_t p = 0; p < 3; ++p)
      if (auto s = load_plane(p, records[p], out.planes[p]); !s) return s.error();
    if (lookup)
      if (auto s = load_lookup(*lookup, records, out.placement); !s) return s.error();
    return out;
  }

private:
  Error at(Diag id, std::size_t section, std::uint64_t offset, std::string what) const {
    return make_error(f_.name(), id, f_.section_label(section), offset, std::move(what));
  }

  Result<std::size_t> require(SectionType type, std::uint8_t plane) const {
    if (auto i = f_.find(type, object_, plane)) return *i;
    const std::string owner = plane == kNoPlane ? fmt::format("object {}", object_)
                                                : fmt::format("object {} plane {}", object_, kPlaneNames[plane]);
    return make_error(f_.name(), Diag::missing_section, owner, f_.header().header_size,
                      fmt::format("no {} section", section_type_name(static_cast<std::uint32_t>(type))));
  }

  Status load_info(SlfObject& out) {
    auto idx = require(SectionType::object_info, kNoPlane);
    if (!idx) return idx.error();
    auto data = read_payload(f_, idx.value());
    if (!data) return data.error();
    const Payload& d = data.value();
    if (d.bytes.size() < kObjectInfoSize)
      return at(Diag::bad_section_size, d.index, d.offset,
                fmt::format("holds {} bytes, the object record needs {}", d.bytes.size(), kObjectInfoSize));
    const ObjectInfo o = decode_object_info(d.bytes);
    info_ = o;
    if (o.name_length != d.bytes.size() - kObjectInfoSize)
      return at(Diag::bad_section_size, d.index, d.offset + object_field::name_length,
                fmt::format("name of {} bytes, but the section holds {} after the record", o.name_length,
                            d.bytes.size() - kObjectInfoSize));
    if (o.placement >= kPlacementKindCount)
      return at(Diag::bad_object_info, d.index, d.offset + object_field::placement,
                fmt::format("unknown placement kind {}", o.placement));
    if (!o.reserved_zero()) return at(Diag::bad_object_info, d.index, d.offset, "reserved field is not 0");
    for (const auto& [v, field] : {std::pair{o.peak, object_field::peak}, std::pair{o.rgb_psnr_eq5, object_field::rgb_psnr_eq5},
                                   std::pair{o.rgb_psnr, object_field::rgb_psnr}, std::pair{o.rgb_rmse, object_field::rgb_rmse}})
      if (std::isnan(v)) return at(Diag::bad_object_info, d.index, d.offset + field, "value is NaN");
    const auto* name = reinterpret_cast<const char*>(d.bytes.data() + kObjectInfoSize);
    out.name.assign(name, o.name_length);
    out.placement = {static_cast<PlacementKind>(o.placement), o.width, o.height, o.vertex_count, o.uv_set, {}};
    out.bake = {o.bake_m1, o.bake_m2, o.spp, o.seed, o.peak};
    out.rgb = {o.rgb_psnr_eq5, o.rgb_psnr, o.rgb_rmse, 0};
    return {};
  }

  Status load_plane_info(std::uint8_t plane, PlaneRecord& r) {
    auto idx = require(SectionType::plane_info, plane);
    if (!idx) return idx.error();
    r.section = idx.value();
    auto data = read_payload(f_, r.section);
    if (!data) return data.error();
    const Payload& d = data.value();
    // A later minor version may append fields; this version's files hold exactly the record.
    const bool longer_ok = f_.header().minor > kMinorVersion;
    if (d.bytes.size() < kPlaneInfoSize || (d.bytes.size() != kPlaneInfoSize && !longer_ok))
      return at(Diag::bad_section_size, d.index, d.offset,
                fmt::format("holds {} bytes, the plane record is {}", d.bytes.size(), kPlaneInfoSize));
    const PlaneInfo p = decode_plane_info(d.bytes);
    r.info = p;
    auto bad = [&](std::size_t field, std::string what) { return at(Diag::bad_plane_info, d.index, d.offset + field, std::move(what)); };
    if (p.method >= kMethodCount) return bad(plane_field::method, fmt::format("unknown method {}", p.method));
    if (p.subsample != 1 && p.subsample != 2) return bad(plane_field::subsample, fmt::format("subsample {} is not 1 or 2", p.subsample));
    if ((p.flags & ~kPlaneKnownFlags) != 0) return bad(plane_field::flags, fmt::format("unknown flags {:#x}", p.flags));
    if (p.reserved != 0) return bad(plane_field::reserved, "reserved field is not 0");
    if (p.m1 == 0 || p.m2 == 0 || p.m1 > 4096 || p.m2 > 4096)
      return bad(plane_field::m1, fmt::format("angular resolution {}x{} out of range 1..4096", p.m1, p.m2));
    if (p.atoms == 0) return bad(plane_field::atoms, "atom count is 0");
    if (const MethodTraits& traits = method_traits(static_cast<Method>(p.method)); p.atoms > traits.max_atoms)
      return bad(plane_field::atoms, fmt::format("{} atoms, at most {} for {}", p.atoms, traits.max_atoms, traits.display_name));
    if (p.clusters == 0) return bad(plane_field::clusters, "cluster count is 0");
    // total is between the largest count (some HRDF has it) and n * layers (all have it).
    const std::uint64_t most = sat_mul(p.n, p.layers);
    if (p.coefficient_total > most || (p.n > 0 && p.coefficient_total < p.layers) ||
        ((p.flags & kPlaneUniformCounts) != 0 && p.coefficient_total != most))
      return bad(plane_field::coefficient_total,
                 fmt::format("{} coefficients do not fit {} HRDFs with at most {} each{}", p.coefficient_total, p.n,
                             p.layers, (p.flags & kPlaneUniformCounts) != 0 ? " (uniform)" : ""));
    for (const auto& [v, field] : {std::pair{p.epsilon, plane_field::epsilon}, std::pair{p.psnr_eq5, plane_field::psnr_eq5},
                                   std::pair{p.psnr, plane_field::psnr}, std::pair{p.rmse, plane_field::rmse}})
      if (std::isnan(v)) return bad(field, "value is NaN");
    const auto layout = plane_layout(p);
    if (!layout) return bad(plane_field::n, "section sizes overflow 64 bits");
    if (layout->index_bits > 32 || layout->cluster_bits > 32 || layout->count_bits > 32)
      return bad(plane_field::atoms, "index fields wider than 32 bits");
    r.layout = *layout;
    return {};
  }

  // Bytes the EncodedPlane and the loader's scratch will hold.
  static std::uint64_t estimate(const PlaneRecord& r) {
    const PlaneInfo& p = r.info;
    std::uint64_t m = sat_mul(p.n, 4 + 2 + 8 + 8);        // cluster_of, exemplar_of, offsets, counts
    m = sat_add(m, sat_mul(p.coefficient_total, 8));      // coefficients
    m = sat_add(m, sat_mul(sat_mul(r.layout.dictionary_floats, p.clusters), 4));
    m = sat_add(m, sat_mul(sat_add(p.clusters, 1), 8));   // dictionary offsets
    m = sat_add(m, sat_mul(sat_add(p.layers, 1), 16));    // LOD starts and cursors
    return m;
  }

  bool expected(const PlaneRecord& r, std::uint32_t type) const {
    switch (static_cast<SectionType>(type)) {
    case SectionType::exemplars: return r.layout.has_exemplars;
    case SectionType::coefficient_counts: return r.layout.has_counts;
    case SectionType::coefficient_indices: return r.layout.has_indices;
    default: return true;
    }
  }

  Status check_unexpected(const std::array<PlaneRecord, 3>& records) const {
    for (const std::size_t i : f_.known_sections_of(object_)) {
      const SectionEntry& e = f_.sections()[i];
      if (!is_plane_section(e.type)) continue;
      if (!expected(records[e.plane], e.type))
        return make_error(f_.name(), Diag::unexpected_section, f_.section_label(i),
                          f_.header().header_size + i * kSectionEntrySize,
                          fmt::format("the plane record rules out a {} section", section_type_name(e.type)));
    }
    return {};
  }

  Result<Payload> sized(SectionType type, std::uint8_t plane, std::uint64_t size) const {
    auto idx = require(type, plane);
    if (!idx) return idx.error();
    auto data = read_payload(f_, idx.value());
    if (!data) return data.error();
    if (data.value().bytes.size() != size)
      return at(Diag::bad_section_size, idx.value(), data.value().offset,
                fmt::format("holds {} bytes, the plane record implies {}", data.value().bytes.size(), size));
    return data;
  }

  // Packed sections end with zero bits, so that each plane has exactly one encoding.
  Status check_tail(const Payload& d, std::uint64_t count, unsigned bits) const {
    const std::uint64_t used = count * bits; // sized() checked this fits the section
    if (used % 8 == 0 || d.bytes.empty()) return {};
    const auto last = static_cast<unsigned>(d.bytes.back());
    if ((last >> (used % 8)) != 0)
      return at(Diag::nonzero_padding, d.index, d.offset + d.bytes.size() - 1, "unused bits of the last byte are not 0");
    return {};
  }

  Status load_plane(std::uint8_t plane, const PlaneRecord& r, SlfPlane& out) {
    const PlaneInfo& p = r.info;
    const PlaneLayout& l = r.layout;
    const std::size_t n = static_cast<std::size_t>(p.n);
    const std::size_t total = static_cast<std::size_t>(p.coefficient_total);

    auto lod = sized(SectionType::lod_table, plane, l.lod_table);
    if (!lod) return lod.error();
    auto map = sized(SectionType::cluster_map, plane, l.cluster_map);
    if (!map) return map.error();
    if (auto s = check_tail(map.value(), p.n, l.cluster_bits); !s) return s;
    auto dict = sized(SectionType::dictionary, plane, l.dictionary);
    if (!dict) return dict.error();
    auto values = sized(SectionType::coefficient_values, plane, l.values);
    if (!values) return values.error();

    // Counts: from the section, or uniform.
    std::vector<std::uint32_t> counts(n, p.layers);
    if (l.has_counts) {
      auto cs = sized(SectionType::coefficient_counts, plane, l.counts);
      if (!cs) return cs.error();
      if (auto s = check_tail(cs.value(), p.n, l.count_bits); !s) return s;
      std::uint64_t sum = 0;
      std::uint32_t largest = 0;
      for (std::size_t i = 0; i < n; ++i) {
        counts[i] = unpack_bits(cs.value().bytes, i, l.count_bits);
        if (counts[i] > p.layers)
          return at(Diag::bad_coefficient_counts, cs.value().index, cs.value().offset + i * l.count_bits / 8,
                    fmt::format("HRDF {} has {} coefficients, more than the plane's {} layers", i, counts[i], p.layers));
        sum += counts[i];
        largest = std::max(largest, counts[i]);
      }
      if (sum != p.coefficient_total || (n > 0 && largest != p.layers))
        return at(Diag::bad_coefficient_counts, cs.value().index, cs.value().offset,
                  fmt::format("counts sum to {} with largest {}, the plane record says {} and {}", sum, largest,
                              p.coefficient_total, p.layers));
    }

    // LOD table: layer j starts where the HRDFs with more than j coefficients begin.
    const std::vector<std::uint64_t> starts = layer_starts(counts, p.layers);
    {
      const Payload& t = lod.value();
      for (std::size_t j = 0; j <= p.layers; ++j) {
        const auto stored = get<std::uint64_t>(t.bytes, j * 8);
        if (stored != starts[j])
          return at(Diag::bad_lod_table, t.index, t.offset + j * 8,
                    fmt::format("layer {} starts at coefficient {}, the counts give {}", j, stored, starts[j]));
      }
    }

    EncodedPlane e;
    e.method = static_cast<Method>(p.method);
    e.m1 = p.m1;
    e.m2 = p.m2;
    e.subsample = p.subsample;
    e.atoms = p.atoms;
    e.cluster_of.resize(n);
    for (std::size_t i = 0; i < n; ++i) e.cluster_of[i] = unpack_bits(map.value().bytes, i, l.cluster_bits);
    e.dictionary_offset.resize(std::size_t{p.clusters} + 1);
    for (std::size_t c = 0; c <= p.clusters; ++c) e.dictionary_offset[c] = c * l.dictionary_floats;
    e.dictionary.resize(static_cast<std::size_t>(l.dictionary / 2));
    for (std::size_t j = 0; j < e.dictionary.size(); ++j)
      e.dictionary[j] = half_value(get<std::uint16_t>(dict.value().bytes, 2 * j));
    if (l.has_exemplars) {
      auto ex = sized(SectionType::exemplars, plane, l.exemplars);
      if (!ex) return ex.error();
      if (auto s = check_tail(ex.value(), p.n, l.exemplar_bits); !s) return s;
      e.exemplar_of.resize(n);
      // exemplar_bits <= 16 (atoms <= 65536); ids >= atoms are validate()'s to report.
      for (std::size_t i = 0; i < n; ++i)
        e.exemplar_of[i] = static_cast<std::uint16_t>(unpack_bits(ex.value().bytes, i, l.exemplar_bits));
    }
    std::optional<Payload> indices;
    if (l.has_indices) {
      auto ix = sized(SectionType::coefficient_indices, plane, l.indices);
      if (!ix) return ix.error();
      if (auto s = check_tail(ix.value(), p.coefficient_total, l.index_bits); !s) return s;
      indices = std::move(ix).value(); // moving the owned vector keeps its buffer: the span stays valid
    }
    e.coefficient_offset.resize(n + 1);
    for (std::size_t i = 0; i < n; ++i) e.coefficient_offset[i + 1] = e.coefficient_offset[i] + counts[i];
    // Rank-major to HRDF-major: coefficient r of HRDF i is the next unused one of layer r.
    e.coefficients.resize(total);
    std::vector<std::uint64_t> cursor(starts.begin(), starts.end() - 1);
    const std::span<const std::byte> vals = values.value().bytes;
    const std::uint32_t col_mask = (1u << l.col_bits) - 1u;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t rank = 0; rank < counts[i]; ++rank) {
        const std::uint64_t s = cursor[rank]++;
        Coefficient& c = e.coefficients[e.coefficient_offset[i] + rank];
        c.value = half_value(get<std::uint16_t>(vals, static_cast<std::size_t>(2 * s)));
        if (!indices) {
          c.index = rank;
        } else {
          const std::uint32_t v = unpack_bits(indices->bytes, s, l.index_bits);
          c.index = method_traits(e.method).index == IndexScheme::position ? ceob_index(v >> l.col_bits, v & col_mask) : v;
        }
      }
    }
    if (const std::string problem = validate(e); !problem.empty())
      return at(Diag::invalid_plane, r.section, f_.sections()[r.section].offset,
                fmt::format("plane {}: {}", kPlaneNames[plane], problem));
    out.encoded = std::move(e);
    out.params = {p.tau, p.k, p.t, p.epsilon};
    out.metrics = {p.psnr_eq5, p.psnr, p.rmse, p.bytes};
    return {};
  }

  // The sample lookup section (index i): entries as the placement implies, each HRDF index + 1
  // at lookup_bits(n), n shared by the three planes; decoded into out.lookup (-1: no HRDF).
  Status load_lookup(std::size_t i, const std::array<PlaneRecord, 3>& records, Placement& out) const {
    auto data = read_payload(f_, i);
    if (!data) return data.error();
    const Payload& d = data.value();
    const std::uint64_t n = records[0].info.n;
    if (records[1].info.n != n || records[2].info.n != n)
      return at(Diag::bad_sample_lookup, i, d.offset,
                fmt::format("the planes hold {}, {} and {} HRDFs: a lookup needs one count", n, records[1].info.n,
                            records[2].info.n));
    if (n > kMaxLookupHrdfs)
      return at(Diag::bad_sample_lookup, i, d.offset,
                fmt::format("{} HRDFs, more than a lookup can index ({})", n, kMaxLookupHrdfs));
    const bool texel = info_.placement == static_cast<std::uint8_t>(PlacementKind::texel_grid);
    const std::string placement = texel ? fmt::format("texel grid {}x{}", info_.width, info_.height)
                                        : fmt::format("{} vertices", info_.vertex_count);
    const std::uint64_t entries = lookup_entries(info_);
    if (entries == 0)
      return at(Diag::bad_sample_lookup, i, d.offset, fmt::format("the placement ({}) has no entries to look up", placement));
    const unsigned bits = lookup_bits(n);
    const auto size = packed_bytes(entries, bits);
    if (!size || d.bytes.size() != *size)
      return at(Diag::bad_section_size, i, d.offset,
                fmt::format("holds {} bytes, the placement ({}) implies {} entries of {} bits: {} bytes", d.bytes.size(),
                            placement, entries, bits, size ? fmt::format("{}", *size) : std::string("overflowing")));
    if (auto s = check_tail(d, entries, bits); !s) return s;
    out.lookup.resize(static_cast<std::size_t>(entries));
    for (std::uint64_t j = 0; j < entries; ++j) {
      const std::uint32_t v = unpack_bits(d.bytes, j, bits); // index + 1; bits <= 31
      if (v > n)
        return at(Diag::bad_sample_lookup, i, d.offset + j * bits / 8,
                  fmt::format("{} names HRDF {}, the object has {}",
                              texel ? fmt::format("texel ({}, {})", j % info_.width, j / info_.width)
                                    : fmt::format("vertex {}", j),
                              v - 1, n));
      out.lookup[static_cast<std::size_t>(j)] = static_cast<std::int32_t>(v) - 1;
    }
    return {};
  }

  const SlfFile& f_;
  std::uint32_t object_;
  ObjectInfo info_; // the object record, once load_info() has read it
};

} // namespace

Result<SlfObject> load_object(const SlfFile& file, std::uint32_t object) {
  if (object >= file.header().object_count)
    return make_error(file.name(), Diag::bad_section_id, "header", header_field::object_count,
                      fmt::format("object {} requested, the file has {}", object, file.header().object_count));
  auto out = ObjectLoader(file, object).run();
  if (out) {
    SlfObject& o = out.value();
    o.rgb.bytes = o.planes[0].metrics.bytes + o.planes[1].metrics.bytes + o.planes[2].metrics.bytes;
  }
  return out;
}

Result<SlfAsset> load_asset(const SlfFile& file) {
  SlfAsset asset;
  asset.objects.reserve(std::min<std::size_t>(file.header().object_count, file.sections().size()));
  for (std::uint32_t o = 0; o < file.header().object_count; ++o) {
    auto object = load_object(file, o);
    if (!object) return object.error();
    asset.objects.push_back(std::move(object).value());
  }
  return asset;
}

Result<SlfAsset> load_asset(const std::filesystem::path& path, const ReadOptions& options) {
  auto file = SlfFile::open(path, options);
  if (!file) return file.error();
  return load_asset(file.value());
}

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
      if (is_known(e.type)) object_bad[e.object] = true;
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
