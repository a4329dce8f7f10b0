// SPDX-License-Identifier: Apache-2.0
// The .slf on-disk layout, defined once (docs/format.md is its prose spec). The writer
// (cooker/src/format/slf_writer.cpp) and the reader (runtime/src/format/slf_reader.cpp) encode
// and decode every fixed record, bit field and checksum through the functions below; neither
// holds an offset, a size or a constant of its own.
//
// File = header (kHeaderSize bytes, possibly longer in later minor versions: header_size)
//        + section table (section_count entries of kSectionEntrySize bytes)
//        + sections, each at a multiple of kAlignment, in table order, zero padding between.
// Every integer is little-endian, every float IEEE 754 (f64 in records, fp16 in payloads);
// records are encoded field by field with the put/get helpers, never by copying structs, so
// the bytes do not depend on the host's byte order or padding.
//
// Everything here is pure and thread-safe. decode_* functions read exactly the record's
// bytes and check nothing else: semantic validation is the reader's job.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "slf/core/encoded_plane.h"

namespace slf::format {

// ---- identification, versioning, features ----------------------------------------------

// PNG-style: a non-ASCII first byte, then CR LF, ^Z, LF catch text-mode transfers.
inline constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'S', 'L', 'F', '\r', '\n', 0x1A, '\n'};
// A reader rejects any other major version; a newer minor version of the same major adds
// content an older reader skips (longer header, new section types, optional feature bits) or
// refuses (required feature bits, plane flags it does not know).
// 1.1 added the sample lookup section (SectionType::sample_lookup); 1.0 files have none.
// 1.2 added the plane flag kPlaneClusterMeans, which 1.0 and 1.1 readers refuse (unknown flag).
inline constexpr std::uint16_t kMajorVersion = 1;
inline constexpr std::uint16_t kMinorVersion = 2;
inline constexpr std::uint64_t kAlignment = 16;

// Required features: a reader that does not know a set bit must reject the file.
inline constexpr std::uint64_t kFeatureZstd = 1ull << 0; // some section is zstd-compressed
inline constexpr std::uint64_t kKnownRequiredFeatures = kFeatureZstd;
// Optional features: unknown bits are ignored. Version 1.0 defines none.
inline constexpr std::uint64_t kKnownOptionalFeatures = 0;

// ---- little-endian field access ----------------------------------------------------------

template <class T>
inline void put(std::span<std::byte> out, std::size_t at, T value) {
  static_assert(std::is_integral_v<T> || std::is_floating_point_v<T>);
  using U = std::conditional_t<sizeof(T) == 8, std::uint64_t,
                               std::conditional_t<sizeof(T) == 4, std::uint32_t,
                                                  std::conditional_t<sizeof(T) == 2, std::uint16_t, std::uint8_t>>>;
  const U bits = std::bit_cast<U>(value);
  for (std::size_t b = 0; b < sizeof(T); ++b) out[at + b] = static_cast<std::byte>((bits >> (8 * b)) & 0xFFu);
}

template <class T>
inline T get(std::span<const std::byte> in, std::size_t at) {
  static_assert(std::is_integral_v<T> || std::is_floating_point_v<T>);
  using U = std::conditional_t<sizeof(T) == 8, std::uint64_t,
                               std::conditional_t<sizeof(T) == 4, std::uint32_t,
                                                  std::conditional_t<sizeof(T) == 2, std::uint16_t, std::uint8_t>>>;
  U bits = 0;
  for (std::size_t b = 0; b < sizeof(T); ++b) bits = static_cast<U>(bits | (static_cast<U>(in[at + b]) << (8 * b)));
  return std::bit_cast<T>(bits);
}

// ---- header ------------------------------------------------------------------------------

inline constexpr std::size_t kHeaderSize = 64;
namespace header_field {
inline constexpr std::size_t magic = 0;              // u8[8]
inline constexpr std::size_t major = 8;              // u16
inline constexpr std::size_t minor = 10;             // u16
inline constexpr std::size_t header_size = 12;       // u32: bytes before the section table
inline constexpr std::size_t required_features = 16; // u64
inline constexpr std::size_t optional_features = 24; // u64
inline constexpr std::size_t file_size = 32;         // u64
inline constexpr std::size_t section_count = 40;     // u32
inline constexpr std::size_t object_count = 44;      // u32
inline constexpr std::size_t reserved = 48;          // u64, zero
inline constexpr std::size_t checksum = 56;          // u64: header_checksum()
} // namespace header_field

struct Header {
  std::uint16_t major = kMajorVersion;
  std::uint16_t minor = kMinorVersion;
  std::uint32_t header_size = kHeaderSize;
  std::uint64_t required_features = 0;
  std::uint64_t optional_features = 0;
  std::uint64_t file_size = 0;
  std::uint32_t section_count = 0;
  std::uint32_t object_count = 0;
  std::uint64_t reserved = 0;
  std::uint64_t checksum = 0;
};

// Writes the magic and every field into out[0, kHeaderSize).
void encode_header(const Header& h, std::span<std::byte> out);
// Reads the fields (not the magic) from in[0, kHeaderSize). Requires in.size() >= kHeaderSize.
Header decode_header(std::span<const std::byte> in);
bool has_magic(std::span<const std::byte> in); // in.size() >= 8 and the first 8 bytes match

// ---- section table -----------------------------------------------------------------------

enum class SectionType : std::uint32_t {
  object_info = 1,         // per object: ObjectInfo record + name
  plane_info = 2,          // per plane: PlaneInfo record
  lod_table = 3,           // per plane: (layers + 1) u64 layer starts, in coefficients
  cluster_map = 4,         // per plane: n cluster ids, packed (cluster_bits)
  exemplars = 5,           // per CEOB plane: n exemplar ids, packed (exemplar_bits)
  coefficient_counts = 6,  // per plane without uniform counts: n counts, packed (count_bits)
  dictionary = 7,          // per plane: clusters * (dictionary_floats - stored_mean_gap) fp16 values
  coefficient_values = 8,  // per plane: coefficient_total fp16 values, rank-major
  coefficient_indices = 9, // per plane without implicit indices: coefficient_total indices, packed, rank-major
  sample_lookup = 10,      // per object, optional (1.1): lookup_entries() values index + 1, packed (lookup_bits)
};
inline constexpr std::uint32_t kSectionTypeMax = 10; // 1..kSectionTypeMax known; others skipped
// Object-level sections (plane field kNoPlane): object info and sample lookup; all others are per plane.
inline constexpr bool is_object_section(std::uint32_t type) {
  return type == static_cast<std::uint32_t>(SectionType::object_info) ||
         type == static_cast<std::uint32_t>(SectionType::sample_lookup);
}
std::string_view section_type_name(std::uint32_t type); // "coefficient values", "unknown"

enum class Compression : std::uint8_t { none = 0, zstd = 1 };
inline constexpr std::uint8_t kNoPlane = 0xFF; // plane field of object-level sections

inline constexpr std::size_t kSectionEntrySize = 48;
namespace entry_field {
inline constexpr std::size_t type = 0;         // u32 SectionType
inline constexpr std::size_t object = 4;       // u32 object index
inline constexpr std::size_t plane = 8;        // u8 PlaneId, or kNoPlane
inline constexpr std::size_t compression = 9;  // u8 Compression
inline constexpr std::size_t reserved0 = 10;   // u16, zero
inline constexpr std::size_t reserved1 = 12;   // u32, zero
inline constexpr std::size_t offset = 16;      // u64 absolute, multiple of kAlignment
inline constexpr std::size_t stored_size = 24; // u64 bytes in the file
inline constexpr std::size_t size = 32;        // u64 bytes after decompression
inline constexpr std::size_t checksum = 40;    // u64 XXH3-64 of the stored bytes
} // namespace entry_field

struct SectionEntry {
  std::uint32_t type = 0;
  std::uint32_t object = 0;
  std::uint8_t plane = kNoPlane;
  Compression compression = Compression::none;
  std::uint16_t reserved0 = 0;
  std::uint32_t reserved1 = 0;
  std::uint64_t offset = 0;
  std::uint64_t stored_size = 0;
  std::uint64_t size = 0;
  std::uint64_t checksum = 0;
};

void encode_section_entry(const SectionEntry& e, std::span<std::byte> out); // out[0, kSectionEntrySize)
SectionEntry decode_section_entry(std::span<const std::byte> in);

// XXH3-64 (seed 0) of `bytes`: the section checksum.
std::uint64_t checksum(std::span<const std::byte> bytes);
// XXH3-64 (seed 0) of header + table = in[0, header_size + section_count * kSectionEntrySize)
// with the 8 bytes of header_field::checksum taken as zero. Requires in.size() >= kHeaderSize.
std::uint64_t header_checksum(std::span<const std::byte> header_and_table);

// ---- object info -------------------------------------------------------------------------

inline constexpr std::size_t kObjectInfoSize = 88; // fixed part; the name's UTF-8 bytes follow
namespace object_field {
inline constexpr std::size_t name_length = 0;  // u32
inline constexpr std::size_t placement = 4;    // u8 PlacementKind; bytes 5..7 zero
inline constexpr std::size_t width = 8;        // u32
inline constexpr std::size_t height = 12;      // u32
inline constexpr std::size_t vertex_count = 16; // u64
inline constexpr std::size_t uv_set = 24;      // u32; 28..31 zero
inline constexpr std::size_t bake_m1 = 32;     // u32
inline constexpr std::size_t bake_m2 = 36;     // u32
inline constexpr std::size_t spp = 40;         // u32; 44..47 zero
inline constexpr std::size_t seed = 48;        // u64
inline constexpr std::size_t peak = 56;        // f64
inline constexpr std::size_t rgb_psnr_eq5 = 64; // f64
inline constexpr std::size_t rgb_psnr = 72;    // f64
inline constexpr std::size_t rgb_rmse = 80;    // f64
} // namespace object_field

struct ObjectInfo {
  std::uint32_t name_length = 0;
  std::uint8_t placement = 0;
  std::array<std::uint8_t, 3> reserved0{};
  std::uint32_t width = 0, height = 0;
  std::uint64_t vertex_count = 0;
  std::uint32_t uv_set = 0, reserved1 = 0;
  std::uint32_t bake_m1 = 0, bake_m2 = 0, spp = 0, reserved2 = 0;
  std::uint64_t seed = 0;
  double peak = 0.0, rgb_psnr_eq5 = 0.0, rgb_psnr = 0.0, rgb_rmse = 0.0;
  bool reserved_zero() const { return reserved0 == std::array<std::uint8_t, 3>{} && reserved1 == 0 && reserved2 == 0; }
};
void encode_object_info(const ObjectInfo& o, std::span<std::byte> out); // out[0, kObjectInfoSize)
ObjectInfo decode_object_info(std::span<const std::byte> in);

// ---- sample lookup (1.1) ------------------------------------------------------------------

// The texel -> HRDF (or vertex -> HRDF) lookup of an object (Placement::lookup): one entry per
// texel of the width x height grid (row-major, row 0 at v = 0) or per vertex, each the HRDF
// index, or -1 where there is none, stored as index + 1 (0 = none) in lookup_bits(n) bits,
// packed like every other packed field. n is the object's HRDF count (every plane's n); the
// index must fit an int32, so n <= kMaxLookupHrdfs.
inline constexpr std::uint64_t kMaxLookupHrdfs = 0x7FFFFFFFu;
// Entries the placement implies: width * height (texel grid, kind 0) or vertex_count (vertex,
// kind 1); 0 for an unknown kind.
std::uint64_t lookup_entries(const ObjectInfo& o);
unsigned lookup_bits(std::uint64_t n); // bits_for(n + 1)

// ---- plane info --------------------------------------------------------------------------

inline constexpr std::uint8_t kPlaneUniformCounts = 1u << 0;    // every HRDF has `layers` coefficients: no counts section
inline constexpr std::uint8_t kPlaneImplicitIndices = 1u << 1;  // coefficient r of every HRDF has index r: no indices section
// CEOB only: each cluster's dictionary starts with its mean (m1*m2 values). Without it the
// means are all zero and not stored: the reader restores them (encoded_plane.h's layout).
inline constexpr std::uint8_t kPlaneClusterMeans = 1u << 2;
inline constexpr std::uint8_t kPlaneKnownFlags = kPlaneUniformCounts | kPlaneImplicitIndices | kPlaneClusterMeans;

inline constexpr std::size_t kPlaneInfoSize = 88;
namespace plane_field {
inline constexpr std::size_t method = 0;      // u8 Method
inline constexpr std::size_t subsample = 1;   // u8: 1 or 2
inline constexpr std::size_t flags = 2;       // u8 kPlane* bits
inline constexpr std::size_t reserved = 3;    // u8, zero
inline constexpr std::size_t m1 = 4;          // u16: encoded angular resolution
inline constexpr std::size_t m2 = 6;          // u16
inline constexpr std::size_t atoms = 8;       // u32: EncodedPlane::atoms
inline constexpr std::size_t clusters = 12;   // u32
inline constexpr std::size_t n = 16;          // u64 HRDFs
inline constexpr std::size_t coefficient_total = 24; // u64
inline constexpr std::size_t layers = 32;     // u32: the largest per-HRDF coefficient count
inline constexpr std::size_t tau = 36;        // u32: requested parameters (PlaneCodecParams)
inline constexpr std::size_t k = 40;          // u32
inline constexpr std::size_t t = 44;          // u32
inline constexpr std::size_t epsilon = 48;    // f64
inline constexpr std::size_t psnr_eq5 = 56;   // f64: CookMetrics
inline constexpr std::size_t psnr = 64;       // f64
inline constexpr std::size_t rmse = 72;       // f64
inline constexpr std::size_t bytes = 80;      // u64
} // namespace plane_field

struct PlaneInfo {
  std::uint8_t method = 0, subsample = 1, flags = 0, reserved = 0;
  std::uint16_t m1 = 0, m2 = 0;
  std::uint32_t atoms = 0, clusters = 0;
  std::uint64_t n = 0, coefficient_total = 0;
  std::uint32_t layers = 0, tau = 0, k = 0, t = 0;
  double epsilon = 0.0, psnr_eq5 = 0.0, psnr = 0.0, rmse = 0.0;
  std::uint64_t bytes = 0;
};
void encode_plane_info(const PlaneInfo& p, std::span<std::byte> out); // out[0, kPlaneInfoSize)
PlaneInfo decode_plane_info(std::span<const std::byte> in);

// ---- bit packing -------------------------------------------------------------------------

// Bits to store values in [0, count): 0 for count <= 1, else ceil(log2 count). At most 32
// for the counts the format allows.
unsigned bits_for(std::uint64_t count);
// Field i of width `bits` occupies stream bits [i*bits, (i+1)*bits), least significant bit
// first; stream bit s is bit (s % 8) of byte s / 8. Trailing bits of the last byte are zero.
// packed_bytes returns nullopt if count * bits overflows.
std::optional<std::uint64_t> packed_bytes(std::uint64_t count, unsigned bits);
// Precondition: out/in hold packed_bytes(i + 1, bits) bytes, bits <= 32, value < 2^bits.
// pack_bits ORs into `out`, which must start zeroed.
void pack_bits(std::span<std::byte> out, std::uint64_t i, unsigned bits, std::uint32_t value);
std::uint32_t unpack_bits(std::span<const std::byte> in, std::uint64_t i, unsigned bits);

// ---- fp16 --------------------------------------------------------------------------------

// The half whose value is exactly v, or nullopt if there is none (v not representable, NaN).
std::optional<std::uint16_t> exact_half(float v);
float half_value(std::uint16_t bits); // exact widening; NaN and inf bit patterns map to NaN and inf

// ---- per-plane layout --------------------------------------------------------------------

// Everything a PlaneInfo implies about its sections: the bit widths and the exact size of
// each section (0 where the section must be absent). The index of a CEOB coefficient is
// stored as (row << bits_for(m2)) | col in bits_for(m1) + bits_for(m2) bits; of other methods
// as the index itself in bits_for(atoms) bits.
struct PlaneLayout {
  unsigned cluster_bits = 0, exemplar_bits = 0, count_bits = 0, index_bits = 0;
  unsigned row_bits = 0, col_bits = 0; // CEOB
  std::uint64_t dictionary_floats = 0; // per cluster, in memory (dictionary_size)
  std::uint64_t stored_mean_gap = 0;   // per cluster: the floats of a CEOB mean that is not stored (0 or m)
  std::uint64_t lod_table = 0, cluster_map = 0, exemplars = 0, counts = 0, dictionary = 0, values = 0, indices = 0;
  bool has_exemplars = false, has_counts = false, has_indices = false;
};
// nullopt when a size overflows 64 bits or a field is out of the range the format allows
// (method, m1/m2 in 1..4096); the reader reports those before calling it.
std::optional<PlaneLayout> plane_layout(const PlaneInfo& p);

// Bytes of a plane's sections as stored uncompressed (cluster map, exemplar ids, counts, LOD
// table, dictionary, values, indices): what a runtime uploads for the plane, and what the
// cooker reports as its size (Codec::byte_cost is this, so the two can never disagree).
std::uint64_t payload_bytes(const PlaneLayout& layout);

// ---- an EncodedPlane as stored -----------------------------------------------------------

// The shape fields of a validate()d plane's record: method, subsample, flags (uniform counts,
// implicit indices, cluster means), m1, m2, atoms, clusters, n, coefficient_total and layers (the largest
// count). The requested parameters and the metrics are the writer's to fill. nullopt when a
// count exceeds the record's 32-bit fields.
std::optional<PlaneInfo> plane_shape(const EncodedPlane& plane);
// Where each coefficient-rank layer starts in the rank-major coefficient order (the LOD table):
// layer r holds coefficient r of every HRDF that has more than r, in HRDF order; the result has
// layers + 1 entries, the last the total. counts[i] is HRDF i's count, each <= layers. The
// writer lays coefficients out by it and the reader checks the stored table against it.
std::vector<std::uint64_t> layer_starts(std::span<const std::uint32_t> counts, std::uint32_t layers);
// payload_bytes of the plane as the writer stores it. Precondition: validate(plane) passed;
// std::invalid_argument when its counts do not fit the record.
std::uint64_t stored_bytes(const EncodedPlane& plane);

} // namespace slf::format
