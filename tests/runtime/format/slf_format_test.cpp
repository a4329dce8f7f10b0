// SPDX-License-Identifier: Apache-2.0
// The shared layout helpers of slf_format.h: byte order, records, bit packing, fp16.
#include "slf/format/slf_format.h"

#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

namespace slf::format {
namespace {

TEST(SlfFormat, FieldsAreLittleEndian) {
  std::vector<std::byte> b(16);
  put(std::span(b), 0, std::uint32_t{0x01020304});
  put(std::span(b), 4, std::uint16_t{0xA0B0});
  put(std::span(b), 8, 1.0);
  EXPECT_EQ(b[0], std::byte{0x04});
  EXPECT_EQ(b[3], std::byte{0x01});
  EXPECT_EQ(b[4], std::byte{0xB0});
  EXPECT_EQ(b[15], std::byte{0x3F}); // 1.0 = 0x3FF0000000000000
  EXPECT_EQ(b[14], std::byte{0xF0});
  EXPECT_EQ(get<std::uint32_t>(b, 0), 0x01020304u);
  EXPECT_EQ(get<double>(b, 8), 1.0);
}

TEST(SlfFormat, RecordsRoundTrip) {
  std::vector<std::byte> b(kHeaderSize);
  Header h{1, 7, 80, 3, 5, 12345, 9, 2, 0, 0xDEADBEEFCAFEull};
  encode_header(h, b);
  EXPECT_TRUE(has_magic(b));
  const Header r = decode_header(b);
  EXPECT_EQ(r.minor, 7);
  EXPECT_EQ(r.header_size, 80u);
  EXPECT_EQ(r.file_size, 12345u);
  EXPECT_EQ(r.checksum, h.checksum);

  std::vector<std::byte> e(kSectionEntrySize);
  SectionEntry s{8, 3, 2, Compression::zstd, 0, 0, 4096, 100, 300, 42};
  encode_section_entry(s, e);
  const SectionEntry t = decode_section_entry(e);
  EXPECT_EQ(t.type, 8u);
  EXPECT_EQ(t.plane, 2);
  EXPECT_EQ(t.compression, Compression::zstd);
  EXPECT_EQ(t.size, 300u);

  std::vector<std::byte> p(kPlaneInfoSize);
  PlaneInfo pi;
  pi.method = 3;
  pi.m1 = 32;
  pi.n = 1ull << 40;
  pi.epsilon = 0.25;
  pi.bytes = 77;
  encode_plane_info(pi, p);
  const PlaneInfo q = decode_plane_info(p);
  EXPECT_EQ(q.method, 3);
  EXPECT_EQ(q.m1, 32);
  EXPECT_EQ(q.n, 1ull << 40);
  EXPECT_EQ(q.epsilon, 0.25);
  EXPECT_EQ(q.bytes, 77u);
}

TEST(SlfFormat, HeaderChecksumIgnoresItsOwnField) {
  std::vector<std::byte> b(kHeaderSize + kSectionEntrySize);
  encode_header(Header{}, b);
  const std::uint64_t a = header_checksum(b);
  put(std::span(b), header_field::checksum, a);
  EXPECT_EQ(header_checksum(b), a);
  b[kHeaderSize + 3] ^= std::byte{1}; // the table is covered too
  EXPECT_NE(header_checksum(b), a);
}

TEST(SlfFormat, BitsFor) {
  EXPECT_EQ(bits_for(0), 0u);
  EXPECT_EQ(bits_for(1), 0u);
  EXPECT_EQ(bits_for(2), 1u);
  EXPECT_EQ(bits_for(3), 2u);
  EXPECT_EQ(bits_for(4), 2u);
  EXPECT_EQ(bits_for(5), 3u);
  EXPECT_EQ(bits_for(1ull << 32), 32u);
}

TEST(SlfFormat, PackedBitsRoundTripAtEveryWidth) {
  for (unsigned bits = 1; bits <= 32; ++bits) {
    const std::size_t count = 37;
    std::vector<std::byte> b(static_cast<std::size_t>(*packed_bytes(count, bits)));
    std::vector<std::uint32_t> v(count);
    std::uint64_t x = 0x9E3779B97F4A7C15ull;
    for (auto& e : v) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      e = static_cast<std::uint32_t>(x & (bits == 32 ? 0xFFFFFFFFull : (1ull << bits) - 1));
    }
    for (std::size_t i = 0; i < count; ++i) pack_bits(b, i, bits, v[i]);
    for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(unpack_bits(b, i, bits), v[i]) << bits << " bits, field " << i;
  }
  // LSB first: fields 1, 2, 3 at 2 bits are 0b11'10'01 in the first byte.
  std::vector<std::byte> b(1);
  pack_bits(b, 0, 2, 1);
  pack_bits(b, 1, 2, 2);
  pack_bits(b, 2, 2, 3);
  EXPECT_EQ(b[0], std::byte{0b00111001});
}

TEST(SlfFormat, PackedBytesReportOverflow) {
  EXPECT_EQ(packed_bytes(5, 3), 2u);
  EXPECT_EQ(packed_bytes(0, 7), 0u);
  EXPECT_FALSE(packed_bytes(std::numeric_limits<std::uint64_t>::max(), 2).has_value());
}

TEST(SlfFormat, ExactHalfAcceptsOnlyRepresentableValues) {
  EXPECT_EQ(exact_half(1.0f), std::uint16_t{0x3C00});
  EXPECT_EQ(exact_half(-0.0f), std::uint16_t{0x8000});
  EXPECT_FALSE(exact_half(1.0f / 3.0f).has_value());
  EXPECT_FALSE(exact_half(70000.0f).has_value());
  EXPECT_FALSE(exact_half(std::numeric_limits<float>::quiet_NaN()).has_value());
  for (std::uint32_t h = 0; h < 65536; ++h) {
    const float f = half_value(static_cast<std::uint16_t>(h));
    if (std::isnan(f)) continue;
    ASSERT_EQ(exact_half(f), static_cast<std::uint16_t>(h)) << h;
  }
}

TEST(SlfFormat, PlaneLayoutSizes) {
  PlaneInfo p;
  p.method = static_cast<std::uint8_t>(Method::ceob);
  p.m1 = 32;
  p.m2 = 16;
  p.atoms = 16;
  p.clusters = 8;
  p.n = 1024;
  p.layers = 16;
  p.coefficient_total = 1024 * 16;
  p.flags = kPlaneUniformCounts;
  const auto l = plane_layout(p);
  ASSERT_TRUE(l);
  EXPECT_EQ(l->cluster_bits, 3u);
  EXPECT_EQ(l->exemplar_bits, 4u);
  EXPECT_EQ(l->index_bits, 9u);
  EXPECT_FALSE(l->has_counts);
  EXPECT_EQ(l->cluster_map, 1024u * 3 / 8);
  EXPECT_EQ(l->dictionary, 8u * 16 * (32 * 32 + 16 * 16) * 2);
  EXPECT_EQ(l->values, 1024u * 16 * 2);
  EXPECT_EQ(l->indices, 1024u * 16 * 9 / 8);
  EXPECT_EQ(l->lod_table, 17u * 8);
  p.n = std::numeric_limits<std::uint64_t>::max();
  EXPECT_FALSE(plane_layout(p).has_value());
}

} // namespace
} // namespace slf::format
