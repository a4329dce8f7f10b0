// SPDX-License-Identifier: Apache-2.0
// The record codecs, checksums, bit packing and size rules of slf_format.h.
#include "slf/format/slf_format.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include <glm/gtc/packing.hpp>
// The state is on the stack (no allocation), which needs the static-linking declarations.
#define XXH_STATIC_LINKING_ONLY
#include <xxhash.h>

namespace slf::format {

void encode_header(const Header& h, std::span<std::byte> out) {
  for (std::size_t i = 0; i < kMagic.size(); ++i) out[header_field::magic + i] = static_cast<std::byte>(kMagic[i]);
  put(out, header_field::major, h.major);
  put(out, header_field::minor, h.minor);
  put(out, header_field::header_size, h.header_size);
  put(out, header_field::required_features, h.required_features);
  put(out, header_field::optional_features, h.optional_features);
  put(out, header_field::file_size, h.file_size);
  put(out, header_field::section_count, h.section_count);
  put(out, header_field::object_count, h.object_count);
  put(out, header_field::reserved, h.reserved);
  put(out, header_field::checksum, h.checksum);
}

Header decode_header(std::span<const std::byte> in) {
  Header h;
  h.major = get<std::uint16_t>(in, header_field::major);
  h.minor = get<std::uint16_t>(in, header_field::minor);
  h.header_size = get<std::uint32_t>(in, header_field::header_size);
  h.required_features = get<std::uint64_t>(in, header_field::required_features);
  h.optional_features = get<std::uint64_t>(in, header_field::optional_features);
  h.file_size = get<std::uint64_t>(in, header_field::file_size);
  h.section_count = get<std::uint32_t>(in, header_field::section_count);
  h.object_count = get<std::uint32_t>(in, header_field::object_count);
  h.reserved = get<std::uint64_t>(in, header_field::reserved);
  h.checksum = get<std::uint64_t>(in, header_field::checksum);
  return h;
}

bool has_magic(std::span<const std::byte> in) {
  if (in.size() < kMagic.size()) return false;
  for (std::size_t i = 0; i < kMagic.size(); ++i)
    if (in[i] != static_cast<std::byte>(kMagic[i])) return false;
  return true;
}

std::string_view section_type_name(std::uint32_t type) {
  switch (type) {
  case 1: return "object info";
  case 2: return "plane info";
  case 3: return "LOD table";
  case 4: return "cluster map";
  case 5: return "exemplar ids";
  case 6: return "coefficient counts";
  case 7: return "dictionary";
  case 8: return "coefficient values";
  case 9: return "coefficient indices";
  case 10: return "sample lookup";
  default: return "unknown";
  }
}

void encode_section_entry(const SectionEntry& e, std::span<std::byte> out) {
  put(out, entry_field::type, e.type);
  put(out, entry_field::object, e.object);
  put(out, entry_field::plane, e.plane);
  put(out, entry_field::compression, static_cast<std::uint8_t>(e.compression));
  put(out, entry_field::reserved0, e.reserved0);
  put(out, entry_field::reserved1, e.reserved1);
  put(out, entry_field::offset, e.offset);
  put(out, entry_field::stored_size, e.stored_size);
  put(out, entry_field::size, e.size);
  put(out, entry_field::checksum, e.checksum);
}

SectionEntry decode_section_entry(std::span<const std::byte> in) {
  SectionEntry e;
  e.type = get<std::uint32_t>(in, entry_field::type);
  e.object = get<std::uint32_t>(in, entry_field::object);
  e.plane = get<std::uint8_t>(in, entry_field::plane);
  e.compression = static_cast<Compression>(get<std::uint8_t>(in, entry_field::compression));
  e.reserved0 = get<std::uint16_t>(in, entry_field::reserved0);
  e.reserved1 = get<std::uint32_t>(in, entry_field::reserved1);
  e.offset = get<std::uint64_t>(in, entry_field::offset);
  e.stored_size = get<std::uint64_t>(in, entry_field::stored_size);
  e.size = get<std::uint64_t>(in, entry_field::size);
  e.checksum = get<std::uint64_t>(in, entry_field::checksum);
  return e;
}

std::uint64_t checksum(std::span<const std::byte> bytes) { return XXH3_64bits(bytes.data(), bytes.size()); }

std::uint64_t header_checksum(std::span<const std::byte> in) {
  // Streamed in three pieces so that the checksum field counts as zero without a copy.
  XXH3_state_t state;
  XXH3_64bits_reset(&state);
  XXH3_64bits_update(&state, in.data(), header_field::checksum);
  const std::array<std::byte, 8> zero{};
  XXH3_64bits_update(&state, zero.data(), zero.size());
  XXH3_64bits_update(&state, in.data() + kHeaderSize, in.size() - kHeaderSize);
  return XXH3_64bits_digest(&state);
}

void encode_object_info(const ObjectInfo& o, std::span<std::byte> out) {
  put(out, object_field::name_length, o.name_length);
  put(out, object_field::placement, o.placement);
  for (std::size_t i = 0; i < 3; ++i) put(out, object_field::placement + 1 + i, o.reserved0[i]);
  put(out, object_field::width, o.width);
  put(out, object_field::height, o.height);
  put(out, object_field::vertex_count, o.vertex_count);
  put(out, object_field::uv_set, o.uv_set);
  put(out, object_field::uv_set + 4, o.reserved1);
  put(out, object_field::bake_m1, o.bake_m1);
  put(out, object_field::bake_m2, o.bake_m2);
  put(out, object_field::spp, o.spp);
  put(out, object_field::spp + 4, o.reserved2);
  put(out, object_field::seed, o.seed);
  put(out, object_field::peak, o.peak);
  put(out, object_field::rgb_psnr_eq5, o.rgb_psnr_eq5);
  put(out, object_field::rgb_psnr, o.rgb_psnr);
  put(out, object_field::rgb_rmse, o.rgb_rmse);
}

ObjectInfo decode_object_info(std::span<const std::byte> in) {
  ObjectInfo o;
  o.name_length = get<std::uint32_t>(in, object_field::name_length);
  o.placement = get<std::uint8_t>(in, object_field::placement);
  for (std::size_t i = 0; i < 3; ++i) o.reserved0[i] = get<std::uint8_t>(in, object_field::placement + 1 + i);
  o.width = get<std::uint32_t>(in, object_field::width);
  o.height = get<std::uint32_t>(in, object_field::height);
  o.vertex_count = get<std::uint64_t>(in, object_field::vertex_count);
  o.uv_set = get<std::uint32_t>(in, object_field::uv_set);
  o.reserved1 = get<std::uint32_t>(in, object_field::uv_set + 4);
  o.bake_m1 = get<std::uint32_t>(in, object_field::bake_m1);
  o.bake_m2 = get<std::uint32_t>(in, object_field::bake_m2);
  o.spp = get<std::uint32_t>(in, object_field::spp);
  o.reserved2 = get<std::uint32_t>(in, object_field::spp + 4);
  o.seed = get<std::uint64_t>(in, object_field::seed);
  o.peak = get<double>(in, object_field::peak);
  o.rgb_psnr_eq5 = get<double>(in, object_field::rgb_psnr_eq5);
  o.rgb_psnr = get<double>(in, object_field::rgb_psnr);
  o.rgb_rmse = get<double>(in, object_field::rgb_rmse);
  return o;
}

std::uint64_t lookup_entries(const ObjectInfo& o) {
  switch (o.placement) {
  case 0: return std::uint64_t{o.width} * o.height; // u32 * u32 fits u64
  case 1: return o.vertex_count;
  default: return 0;
  }
}

unsigned lookup_bits(std::uint64_t n) { return n == UINT64_MAX ? 64u : bits_for(n + 1); }

void encode_plane_info(const PlaneInfo& p, std::span<std::byte> out) {
  put(out, plane_field::method, p.method);
  put(out, plane_field::subsample, p.subsample);
  put(out, plane_field::flags, p.flags);
  put(out, plane_field::reserved, p.reserved);
  put(out, plane_field::m1, p.m1);
  put(out, plane_field::m2, p.m2);
  put(out, plane_field::atoms, p.atoms);
  put(out, plane_field::clusters, p.clusters);
  put(out, plane_field::n, p.n);
  put(out, plane_field::coefficient_total, p.coefficient_total);
  put(out, plane_field::layers, p.layers);
  put(out, plane_field::tau, p.tau);
  put(out, plane_field::k, p.k);
  put(out, plane_field::t, p.t);
  put(out, plane_field::epsilon, p.epsilon);
  put(out, plane_field::psnr_eq5, p.psnr_eq5);
  put(out, plane_field::psnr, p.psnr);
  put(out, plane_field::rmse, p.rmse);
  put(out, plane_field::bytes, p.bytes);
}

PlaneInfo decode_plane_info(std::span<const std::byte> in) {
  PlaneInfo p;
  p.method = get<std::uint8_t>(in, plane_field::method);
  p.subsample = get<std::uint8_t>(in, plane_field::subsample);
  p.flags = get<std::uint8_t>(in, plane_field::flags);
  p.reserved = get<std::uint8_t>(in, plane_field::reserved);
  p.m1 = get<std::uint16_t>(in, plane_field::m1);
  p.m2 = get<std::uint16_t>(in, plane_field::m2);
  p.atoms = get<std::uint32_t>(in, plane_field::atoms);
  p.clusters = get<std::uint32_t>(in, plane_field::clusters);
  p.n = get<std::uint64_t>(in, plane_field::n);
  p.coefficient_total = get<std::uint64_t>(in, plane_field::coefficient_total);
  p.layers = get<std::uint32_t>(in, plane_field::layers);
  p.tau = get<std::uint32_t>(in, plane_field::tau);
  p.k = get<std::uint32_t>(in, plane_field::k);
  p.t = get<std::uint32_t>(in, plane_field::t);
  p.epsilon = get<double>(in, plane_field::epsilon);
  p.psnr_eq5 = get<double>(in, plane_field::psnr_eq5);
  p.psnr = get<double>(in, plane_field::psnr);
  p.rmse = get<double>(in, plane_field::rmse);
  p.bytes = get<std::uint64_t>(in, plane_field::bytes);
  return p;
}

unsigned bits_for(std::uint64_t count) {
  return count <= 1 ? 0u : static_cast<unsigned>(std::bit_width(count - 1));
}

std::optional<std::uint64_t> packed_bytes(std::uint64_t count, unsigned bits) {
  std::uint64_t total = 0;
  if (__builtin_mul_overflow(count, static_cast<std::uint64_t>(bits), &total)) return std::nullopt;
  return total / 8 + (total % 8 != 0 ? 1 : 0);
}

void pack_bits(std::span<std::byte> out, std::uint64_t i, unsigned bits, std::uint32_t value) {
  std::uint64_t bit = i * bits;
  for (unsigned b = 0; b < bits; ++b, ++bit)
    if ((value >> b) & 1u) out[bit / 8] |= static_cast<std::byte>(1u << (bit % 8));
}

std::uint32_t unpack_bits(std::span<const std::byte> in, std::uint64_t i, unsigned bits) {
  if (bits == 0) return 0;
  // Gather the (at most 5) bytes the field touches, then shift and mask once.
  const std::uint64_t first = i * bits;
  const std::uint64_t last = first + bits - 1;
  std::uint64_t acc = 0;
  for (std::uint64_t byte = first / 8; byte <= last / 8; ++byte)
    acc |= static_cast<std::uint64_t>(in[byte]) << (8 * (byte - first / 8));
  acc >>= first % 8;
  return static_cast<std::uint32_t>(acc & ((std::uint64_t{1} << bits) - 1));
}

std::optional<std::uint16_t> exact_half(float v) {
  if (std::isnan(v)) return std::nullopt; // NaN would round-trip bitwise, but is never a value
  const std::uint16_t h = glm::packHalf1x16(v);
  // Compare bits, not values: -0 must stay -0, and NaN never compares equal.
  if (std::bit_cast<std::uint32_t>(glm::unpackHalf1x16(h)) != std::bit_cast<std::uint32_t>(v)) return std::nullopt;
  return h;
}

float half_value(std::uint16_t bits) { return glm::unpackHalf1x16(bits); }

std::optional<PlaneLayout> plane_layout(const PlaneInfo& p) {
  if (p.method >= kMethodCount || p.m1 == 0 || p.m2 == 0 || p.m1 > 4096 || p.m2 > 4096) return std::nullopt;
  const auto method = static_cast<Method>(p.method);
  const MethodTraits& traits = method_traits(method);
  PlaneLayout l;
  l.cluster_bits = bits_for(p.clusters);
  l.has_exemplars = traits.has_exemplars;
  l.exemplar_bits = l.has_exemplars ? bits_for(p.atoms) : 0;
  l.has_counts = (p.flags & kPlaneUniformCounts) == 0;
  l.count_bits = l.has_counts ? bits_for(std::uint64_t{p.layers} + 1) : 0;
  l.has_indices = (p.flags & kPlaneImplicitIndices) == 0;
  if (traits.index == IndexScheme::position) {
    l.row_bits = bits_for(p.m1);
    l.col_bits = bits_for(p.m2);
    l.index_bits = l.row_bits + l.col_bits;
  } else {
    l.index_bits = bits_for(p.atoms);
  }
  if (!l.has_indices) l.index_bits = 0;
  // dictionary_size: at most 2^32 * 2 * 4096^2 floats, which fits 64 bits.
  l.dictionary_floats = dictionary_size(method, p.m1, p.m2, p.atoms);
  if (method == Method::ceob && (p.flags & kPlaneClusterMeans) == 0) l.stored_mean_gap = std::uint64_t{p.m1} * p.m2;

  std::uint64_t v = 0;
  if (__builtin_add_overflow(std::uint64_t{p.layers}, 1u, &v) || __builtin_mul_overflow(v, 8u, &l.lod_table))
    return std::nullopt;
  const auto cm = packed_bytes(p.n, l.cluster_bits);
  const auto ex = packed_bytes(l.has_exemplars ? p.n : 0, l.exemplar_bits);
  const auto ct = packed_bytes(l.has_counts ? p.n : 0, l.count_bits);
  const auto ix = packed_bytes(l.has_indices ? p.coefficient_total : 0, l.index_bits);
  if (!cm || !ex || !ct || !ix) return std::nullopt;
  l.cluster_map = *cm;
  l.exemplars = *ex;
  l.counts = *ct;
  l.indices = *ix;
  if (__builtin_mul_overflow(l.dictionary_floats - l.stored_mean_gap, std::uint64_t{p.clusters}, &v) ||
      __builtin_mul_overflow(v, 2u, &l.dictionary))
    return std::nullopt;
  if (__builtin_mul_overflow(p.coefficient_total, 2u, &l.values)) return std::nullopt;
  return l;
}

std::uint64_t payload_bytes(const PlaneLayout& l) {
  return l.cluster_map + l.exemplars + l.counts + l.lod_table + l.dictionary + l.values + l.indices;
}

std::optional<PlaneInfo> plane_shape(const EncodedPlane& e) {
  if (e.clusters() > UINT32_MAX) return std::nullopt;
  std::uint32_t layers = 0;
  bool implicit = true;
  for (std::size_t i = 0; i < e.n(); ++i) {
    const std::size_t c = e.coefficient_count(i);
    if (c > UINT32_MAX) return std::nullopt;
    layers = std::max(layers, static_cast<std::uint32_t>(c));
    for (std::size_t r = 0; r < c && implicit; ++r)
      if (e.coefficients[e.coefficient_offset[i] + r].index != r) implicit = false;
  }
  bool uniform = true;
  for (std::size_t i = 0; i < e.n() && uniform; ++i) uniform = e.coefficient_count(i) == layers;
  PlaneInfo info;
  info.method = static_cast<std::uint8_t>(e.method);
  info.subsample = static_cast<std::uint8_t>(e.subsample);
  info.flags = static_cast<std::uint8_t>((uniform ? kPlaneUniformCounts : 0) | (implicit ? kPlaneImplicitIndices : 0) |
                                         (has_cluster_means(e) ? kPlaneClusterMeans : 0));
  info.m1 = static_cast<std::uint16_t>(e.m1);
  info.m2 = static_cast<std::uint16_t>(e.m2);
  info.atoms = e.atoms;
  info.clusters = static_cast<std::uint32_t>(e.clusters());
  info.n = e.n();
  info.coefficient_total = e.coefficients.size();
  info.layers = layers;
  return info;
}

std::vector<std::uint64_t> layer_starts(std::span<const std::uint32_t> counts, std::uint32_t layers) {
  // with_count[c]: HRDFs with exactly c coefficients; layer r holds those with more than r.
  std::vector<std::uint64_t> with_count(std::size_t{layers} + 1, 0);
  for (std::uint32_t c : counts) ++with_count[c];
  std::vector<std::uint64_t> size(layers, 0);
  std::uint64_t above = 0;
  for (std::size_t r = layers; r-- > 0;) {
    above += with_count[r + 1];
    size[r] = above;
  }
  std::vector<std::uint64_t> starts(std::size_t{layers} + 1, 0);
  for (std::size_t r = 0; r < layers; ++r) starts[r + 1] = starts[r] + size[r];
  return starts;
}

std::uint64_t stored_bytes(const EncodedPlane& plane) {
  const std::optional<PlaneInfo> info = plane_shape(plane);
  const std::optional<PlaneLayout> layout = info ? plane_layout(*info) : std::nullopt;
  if (!layout) throw std::invalid_argument("plane: its counts or sizes overflow the format's fields");
  return payload_bytes(*layout);
}

} // namespace slf::format
