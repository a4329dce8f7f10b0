// SPDX-License-Identifier: Apache-2.0
// Shared by the .slf tests of both test executables: the tiny hand-made asset that the golden
// bytes freeze, field-by-field comparison, and helpers that patch a file and re-seal its
// checksums so that a fixture reaches the check it is meant for.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "slf/format/slf_asset.h"
#include "slf/format/slf_format.h"

namespace slf::testing {

// Exactly fp16-representable, varied, signed: ((j * 37) % 29 - 14) / 16.
inline float tiny_value(std::size_t j) { return static_cast<float>(static_cast<int>((j * 37) % 29) - 14) * 0.0625f; }

// One object, three planes covering the layout's variants: Y is CEOB with per-HRDF counts
// (including an HRDF with none) and packed positions; Cb is CPCA at half resolution (uniform
// counts, implicit indices); Cr is SH (one cluster, no dictionary). Its 4x2 texel grid has a
// sample lookup (format 1.1) with uncovered texels (-1) and a covered last texel: 8 entries of
// 3 bits (5 HRDFs + none), 3 bytes.
inline constexpr std::array<std::int32_t, 8> kTinyLookup{0, -1, 1, 2, -1, 3, -1, 4};
inline SlfAsset tiny_asset() {
  SlfAsset a;
  SlfObject& o = a.objects.emplace_back();
  o.name = "tiny";
  o.placement = {PlacementKind::texel_grid, 4, 2, 0, 1, {kTinyLookup.begin(), kTinyLookup.end()}};
  o.bake = {4, 2, 16, 7, 10.0};
  std::size_t v = 0;

  EncodedPlane& y = o.planes[0].encoded;
  y.method = Method::ceob;
  y.m1 = 4;
  y.m2 = 2;
  y.atoms = 2;
  y.cluster_of = {0, 1, 1, 0, 1};
  y.exemplar_of = {0, 1, 0, 1, 1};
  // Each cluster: its mean (8 values, format 1.2's cluster means; taken from their own run of
  // tiny_value so that every later value is 1.1's), then 2 pairs of 16 + 4.
  y.dictionary_offset = {0, 48, 96};
  for (int c = 0; c < 2; ++c) {
    for (std::size_t j = 0; j < 8; ++j) y.dictionary.push_back(tiny_value(1000 + 8 * c + j));
    for (int j = 0; j < 40; ++j) y.dictionary.push_back(tiny_value(v++));
  }
  const std::vector<std::size_t> counts{2, 1, 3, 0, 2};
  y.coefficient_offset = {0};
  for (std::size_t i = 0; i < counts.size(); ++i) {
    for (std::size_t r = 0; r < counts[i]; ++r) {
      const auto row = static_cast<std::uint32_t>((i + 3 * r) % 4);
      const auto col = static_cast<std::uint32_t>((i + r) % 2);
      y.coefficients.push_back({ceob_index(row, col), tiny_value(v++)});
    }
    y.coefficient_offset.push_back(y.coefficients.size());
  }
  o.planes[0].params = {2, 2, 3, 0.01};
  o.planes[0].metrics = {40.5, 35.25, 0.0078125, 123};

  EncodedPlane& cb = o.planes[1].encoded;
  cb.method = Method::cpca;
  cb.m1 = 2;
  cb.m2 = 1;
  cb.subsample = 2;
  cb.atoms = 2;
  cb.cluster_of = {1, 0, 0, 1, 1};
  cb.dictionary_offset = {0, 6, 12};
  for (int j = 0; j < 12; ++j) cb.dictionary.push_back(tiny_value(v++));
  cb.coefficient_offset = {0};
  for (std::size_t i = 0; i < 5; ++i) {
    for (std::uint32_t r = 0; r < 2; ++r) cb.coefficients.push_back({r, tiny_value(v++)});
    cb.coefficient_offset.push_back(cb.coefficients.size());
  }
  o.planes[1].params = {2, 2, 2, 0.0};
  o.planes[1].metrics = {38.0, 33.5, 0.015625, 45};

  EncodedPlane& cr = o.planes[2].encoded;
  cr.method = Method::sh;
  cr.m1 = 4;
  cr.m2 = 2;
  cr.atoms = 4;
  cr.cluster_of = {0, 0, 0, 0, 0};
  cr.dictionary_offset = {0, 0};
  cr.coefficient_offset = {0};
  for (std::size_t i = 0; i < 5; ++i) {
    for (std::uint32_t r = 0; r < 4; ++r) cr.coefficients.push_back({r, tiny_value(v++)});
    cr.coefficient_offset.push_back(cr.coefficients.size());
  }
  o.planes[2].params = {2, 0, 4, 0.0};
  o.planes[2].metrics = {36.0, 31.0, 0.03125, 40};
  o.rgb = {35.0, 30.5, 0.0625, 123 + 45 + 40};
  return a;
}

// The tiny asset as format 1.1 stored it (golden_slf_1_1.h): its CEOB plane without means.
inline SlfAsset tiny_asset_1_1() {
  SlfAsset a = tiny_asset();
  EncodedPlane& y = a.objects[0].planes[0].encoded;
  for (std::size_t c = 0; c < y.clusters(); ++c)
    std::fill_n(y.dictionary.begin() + static_cast<std::ptrdiff_t>(y.dictionary_offset[c]), y.hrdf_size(), 0.0f);
  return a;
}

// The tiny asset as format 1.0 stored it (golden_slf_1_0.h): no means, no sample lookup.
inline SlfAsset tiny_asset_1_0() {
  SlfAsset a = tiny_asset_1_1();
  a.objects[0].placement.lookup.clear();
  return a;
}

inline void expect_same_plane(const EncodedPlane& a, const EncodedPlane& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.m1, b.m1);
  EXPECT_EQ(a.m2, b.m2);
  EXPECT_EQ(a.subsample, b.subsample);
  EXPECT_EQ(a.atoms, b.atoms);
  EXPECT_EQ(a.cluster_of, b.cluster_of);
  EXPECT_EQ(a.dictionary_offset, b.dictionary_offset);
  EXPECT_EQ(a.dictionary, b.dictionary);
  EXPECT_EQ(a.exemplar_of, b.exemplar_of);
  EXPECT_EQ(a.coefficient_offset, b.coefficient_offset);
  EXPECT_EQ(a.coefficients, b.coefficients);
}

inline void expect_same_asset(const SlfAsset& a, const SlfAsset& b) {
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t o = 0; o < a.objects.size(); ++o) {
    const SlfObject& x = a.objects[o];
    const SlfObject& y = b.objects[o];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.placement, y.placement);
    EXPECT_EQ(x.bake, y.bake);
    EXPECT_EQ(x.rgb, y.rgb);
    for (int p = 0; p < 3; ++p) {
      expect_same_plane(x.planes[p].encoded, y.planes[p].encoded, "object " + std::to_string(o) + " plane " + std::to_string(p));
      EXPECT_EQ(x.planes[p].params, y.planes[p].params);
      EXPECT_EQ(x.planes[p].metrics, y.planes[p].metrics);
    }
  }
}

inline std::vector<std::byte> to_bytes(std::span<const unsigned char> raw) {
  std::vector<std::byte> out(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) out[i] = static_cast<std::byte>(raw[i]);
  return out;
}

inline format::SectionEntry entry(const std::vector<std::byte>& file, std::size_t i) {
  return format::decode_section_entry(std::span(file).subspan(format::kHeaderSize + i * format::kSectionEntrySize));
}
inline void set_entry(std::vector<std::byte>& file, std::size_t i, const format::SectionEntry& e) {
  format::encode_section_entry(e, std::span(file).subspan(format::kHeaderSize + i * format::kSectionEntrySize));
}
// Recomputes the header checksum (header + table) after a patch.
inline void reseal_header(std::vector<std::byte>& file) {
  const format::Header h = format::decode_header(file);
  const std::size_t end = h.header_size + std::size_t{h.section_count} * format::kSectionEntrySize;
  format::put(std::span(file), format::header_field::checksum, format::header_checksum(std::span(file).first(end)));
}
// Recomputes section i's checksum over its stored bytes, then the header checksum.
inline void reseal_section(std::vector<std::byte>& file, std::size_t i) {
  format::SectionEntry e = entry(file, i);
  e.checksum = format::checksum(std::span(file).subspan(e.offset, e.stored_size));
  set_entry(file, i, e);
  reseal_header(file);
}
// Index of the first section of this type/object/plane in the file's table.
inline std::size_t find_section(const std::vector<std::byte>& file, format::SectionType type, std::uint8_t plane,
                                std::uint32_t object = 0) {
  const format::Header h = format::decode_header(file);
  for (std::size_t i = 0; i < h.section_count; ++i) {
    const format::SectionEntry e = entry(file, i);
    if (e.type == static_cast<std::uint32_t>(type) && e.plane == plane && e.object == object) return i;
  }
  ADD_FAILURE() << "no such section";
  return 0;
}

// The sections of a file (entries and stored bytes), for rebuilding a variant of it.
struct RawSection {
  format::SectionEntry entry;
  std::vector<std::byte> stored;
};
inline std::vector<RawSection> raw_sections(const std::vector<std::byte>& file) {
  std::vector<RawSection> out;
  const format::Header h = format::decode_header(file);
  for (std::size_t i = 0; i < h.section_count; ++i) {
    RawSection r{entry(file, i), {}};
    r.stored.assign(file.begin() + static_cast<std::ptrdiff_t>(r.entry.offset),
                    file.begin() + static_cast<std::ptrdiff_t>(r.entry.offset + r.entry.stored_size));
    out.push_back(std::move(r));
  }
  return out;
}
// Lays sections out again as the writer does (aligned, in order, checksums and header sealed),
// keeping the given header's versions, features and object count. Only the container: what
// the sections hold is the caller's.
inline std::vector<std::byte> rebuild(format::Header h, std::vector<RawSection> sections) {
  const std::uint64_t table_end = h.header_size + sections.size() * format::kSectionEntrySize;
  std::uint64_t end = table_end;
  for (RawSection& s : sections) {
    s.entry.offset = (end + 15) / 16 * 16;
    s.entry.stored_size = s.stored.size();
    s.entry.checksum = format::checksum(s.stored);
    end = s.entry.offset + s.stored.size();
  }
  h.section_count = static_cast<std::uint32_t>(sections.size());
  h.file_size = end;
  std::vector<std::byte> file(static_cast<std::size_t>(end), std::byte{0});
  format::encode_header(h, file);
  for (std::size_t i = 0; i < sections.size(); ++i) {
    set_entry(file, i, sections[i].entry);
    std::copy(sections[i].stored.begin(), sections[i].stored.end(),
              file.begin() + static_cast<std::ptrdiff_t>(sections[i].entry.offset));
  }
  reseal_header(file);
  return file;
}

} // namespace slf::testing
