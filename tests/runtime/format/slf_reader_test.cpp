// SPDX-License-Identifier: Apache-2.0
// The reader against the golden bytes (1.2, and the frozen 1.1 and 1.0 ones) and hostile variants of
// them: truncations, bit flips, lies in counts, offsets and sizes, zstd bombs, unknown features
// and versions, broken sample lookups.
#include "slf/format/slf_reader.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <zstd.h>

#include "golden_slf.h"
#include "golden_slf_1_0.h"
#include "golden_slf_1_1.h"
#include "slf/decode/decode.h"
#include "slf_test_util.h"

namespace slf::testing {
namespace {

using format::SectionType;

std::vector<std::byte> golden() { return to_bytes(kGoldenSlf); }
std::vector<std::byte> golden_zstd() { return to_bytes(kGoldenSlfZstd); }

Result<SlfAsset> load(const std::vector<std::byte>& bytes, const ReadOptions& options = {}) {
  auto file = SlfFile::from_bytes(bytes, "golden.slf", options);
  if (!file) return file.error();
  return load_asset(file.value());
}

// The diagnostic id a load fails with, or 0 if it loads.
std::uint16_t failure(const std::vector<std::byte>& bytes, const ReadOptions& options = {}) {
  auto r = load(bytes, options);
  return r ? 0 : r.error().code;
}
std::uint16_t id(Diag d) { return static_cast<std::uint16_t>(d); }

bool loads_valid(const Result<SlfAsset>& r) {
  if (!r) return false;
  for (const SlfObject& o : r.value().objects)
    for (const SlfPlane& p : o.planes)
      if (!validate(p.encoded).empty()) return false;
  return true;
}

std::filesystem::path work_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(SLF_TEST_WORK_DIR) / name;
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(SlfGoldenRead, LoadsTheTinyAsset) {
  auto r = load(golden());
  ASSERT_TRUE(r) << r.error().message();
  expect_same_asset(r.value(), tiny_asset());
}

TEST(SlfGoldenRead, LoadsTheZstdGolden) {
  auto r = load(golden_zstd());
  ASSERT_TRUE(r) << r.error().message();
  expect_same_asset(r.value(), tiny_asset());
}

TEST(SlfGoldenRead, LoadsTheSampleLookup) {
  auto r = load(golden());
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_EQ(r.value().objects[0].placement.lookup, std::vector<std::int32_t>(kTinyLookup.begin(), kTinyLookup.end()));
  auto file = SlfFile::from_bytes(golden(), "golden.slf");
  ASSERT_TRUE(file);
  EXPECT_EQ(file.value().header().minor, 2);
  const auto i = file.value().find(SectionType::sample_lookup, 0, format::kNoPlane);
  ASSERT_TRUE(i);
  EXPECT_EQ(file.value().section_label(*i), "section 7 (object 0 sample lookup)");
  EXPECT_EQ(file.value().sections()[*i].size, 3u); // 8 entries of bits(5 + 1) = 3 bits
}

// Format 1.0 files (no sample lookup section) still load, with an empty lookup.
TEST(SlfGoldenRead, LoadsTheFrozen1_0Goldens) {
  for (const auto& bytes : {to_bytes(kGoldenSlf10), to_bytes(kGoldenSlf10Zstd)}) {
    auto file = SlfFile::from_bytes(bytes, "golden_1_0.slf");
    ASSERT_TRUE(file) << file.error().message();
    EXPECT_EQ(file.value().header().minor, 0);
    EXPECT_FALSE(file.value().find(SectionType::sample_lookup, 0, format::kNoPlane));
    auto r = load_asset(file.value());
    ASSERT_TRUE(r) << r.error().message();
    EXPECT_TRUE(r.value().objects[0].placement.lookup.empty());
    expect_same_asset(r.value(), tiny_asset_1_0());
    EXPECT_TRUE(validate_file(file.value()).empty());
  }
}

// Format 1.1 files (CEOB planes without the cluster-means flag) still load, their means zero.
TEST(SlfGoldenRead, LoadsTheFrozen1_1Goldens) {
  for (const auto& bytes : {to_bytes(kGoldenSlf11), to_bytes(kGoldenSlf11Zstd)}) {
    auto file = SlfFile::from_bytes(bytes, "golden_1_1.slf");
    ASSERT_TRUE(file) << file.error().message();
    EXPECT_EQ(file.value().header().minor, 1);
    auto r = load_asset(file.value());
    ASSERT_TRUE(r) << r.error().message();
    expect_same_asset(r.value(), tiny_asset_1_1());
    EXPECT_TRUE(validate_file(file.value()).empty());
  }
}

// 1.2 stores the CEOB plane's means (the plane flag) and only where some mean is non-zero: the
// same plane with zero means is the 1.1 layout, its dictionary section 80 floats shorter.
TEST(SlfGoldenRead, StoresClusterMeansOnlyWhereThereAreAny) {
  auto with = load(golden());
  ASSERT_TRUE(with);
  EXPECT_NE(with.value().objects[0].planes[0].encoded.dictionary, tiny_asset_1_1().objects[0].planes[0].encoded.dictionary);
  auto file = SlfFile::from_bytes(golden(), "golden.slf");
  ASSERT_TRUE(file);
  const auto info = file.value().find(SectionType::plane_info, 0, 0);
  ASSERT_TRUE(info);
  const auto dict = file.value().find(SectionType::dictionary, 0, 0);
  ASSERT_TRUE(dict);
  EXPECT_EQ(file.value().sections()[*dict].size, 2u * 96);
  auto old = SlfFile::from_bytes(to_bytes(kGoldenSlf11), "golden_1_1.slf");
  ASSERT_TRUE(old);
  const auto old_dict = old.value().find(SectionType::dictionary, 0, 0);
  ASSERT_TRUE(old_dict);
  EXPECT_EQ(old.value().sections()[*old_dict].size, 2u * 80);
}

TEST(SlfGoldenRead, DecodesLikeTheInMemoryAsset) {
  auto r = load(golden());
  ASSERT_TRUE(r);
  const SlfAsset want = tiny_asset();
  for (int p = 0; p < 3; ++p) {
    const EncodedPlane& a = r.value().objects[0].planes[p].encoded;
    const EncodedPlane& b = want.objects[0].planes[p].encoded;
    std::vector<float> x(static_cast<std::size_t>(a.full_m1() * a.full_m2())), y(x.size());
    for (std::size_t i = 0; i < a.n(); ++i) {
      decode_hrdf(a, i, x);
      decode_hrdf(b, i, y);
      EXPECT_EQ(x, y) << "plane " << p << " HRDF " << i;
    }
  }
}

TEST(SlfGoldenRead, MapsTheFileAndGivesAlignedZeroCopyViews) {
  const auto path = work_dir("reader") / "golden.slf";
  {
    const auto bytes = golden();
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  auto file = SlfFile::open(path);
  ASSERT_TRUE(file) << file.error().message();
  const SlfFile& f = file.value();
  EXPECT_EQ(f.header().object_count, 1u);
  for (std::size_t i = 0; i < f.sections().size(); ++i) {
    auto view = f.section(i);
    ASSERT_TRUE(view) << view.error().message();
    EXPECT_EQ(view.value().data(), f.bytes().data() + f.sections()[i].offset);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(view.value().data()) % 16, 0u) << "section " << i;
  }
  const auto values = f.find(SectionType::coefficient_values, 0, 0);
  ASSERT_TRUE(values);
  EXPECT_EQ(f.section_label(*values), "section 12 (object 0 plane Y coefficient values)");
  EXPECT_TRUE(validate_file(path).empty());
  auto asset = load_asset(path);
  ASSERT_TRUE(asset);
  expect_same_asset(asset.value(), tiny_asset());
}

TEST(SlfGoldenRead, ZstdSectionsNeedTheDecompressingAccessor) {
  const auto bytes = golden_zstd();
  auto file = SlfFile::from_bytes(bytes, "z.slf");
  ASSERT_TRUE(file);
  const auto dict = file.value().find(SectionType::dictionary, 0, 0);
  ASSERT_TRUE(dict);
  ASSERT_EQ(file.value().sections()[*dict].compression, format::Compression::zstd);
  auto view = file.value().section(*dict);
  ASSERT_FALSE(view);
  EXPECT_EQ(view.error().code, id(Diag::bad_compression));
  auto data = file.value().section_data(*dict);
  ASSERT_TRUE(data) << data.error().message();
  EXPECT_EQ(data.value().size(), 96u * 2); // 2 clusters of a mean (8) and 2 pairs (2 x 20)
}

TEST(SlfReadErrors, MessagesNameTheFileTheSectionAndTheOffset) {
  auto bytes = golden();
  const std::size_t i = find_section(bytes, SectionType::coefficient_values, 0);
  const auto e = entry(bytes, i);
  bytes[e.offset + 3] ^= std::byte{0x10};
  auto r = load(bytes);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, id(Diag::section_checksum));
  EXPECT_EQ(r.error().message().rfind(
                "golden.slf: section 12 (object 0 plane Y coefficient values) at byte " + std::to_string(e.offset) +
                    ": checksum mismatch", 0),
            0u)
      << r.error().message();
}

TEST(SlfReadErrors, MissingFileIsAnIoError) {
  auto r = SlfFile::open(work_dir("reader") / "does-not-exist.slf");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, id(Diag::io_error));
  auto d = SlfFile::open(work_dir("reader"));
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().code, id(Diag::io_error));
}

TEST(SlfTruncation, EveryTruncationIsRejected) {
  for (const auto& full : {golden(), golden_zstd()}) {
    for (std::size_t size = 0; size < full.size(); ++size) {
      const std::vector<std::byte> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(size));
      ASSERT_FALSE(load(cut)) << "truncated to " << size << " of " << full.size() << " bytes";
    }
  }
}

TEST(SlfBitFlip, EveryHeaderAndTableBitFlipIsRejectedOrValid) {
  for (const auto& original : {golden(), golden_zstd()}) {
    const auto h = format::decode_header(original);
    const std::size_t table_end = h.header_size + std::size_t{h.section_count} * format::kSectionEntrySize;
    std::size_t accepted = 0;
    for (std::size_t bit = 0; bit < table_end * 8; ++bit) {
      auto bytes = original;
      bytes[bit / 8] ^= static_cast<std::byte>(1u << (bit % 8));
      auto r = load(bytes);
      if (r) {
        ++accepted;
        ASSERT_TRUE(loads_valid(r)) << "bit " << bit;
      }
    }
    EXPECT_EQ(accepted, 0u) << "the header checksum covers every header and table bit";
  }
}

TEST(SlfBitFlip, EveryPayloadBitFlipIsRejected) {
  const auto original = golden();
  const auto h = format::decode_header(original);
  const std::size_t table_end = h.header_size + std::size_t{h.section_count} * format::kSectionEntrySize;
  for (std::size_t bit = table_end * 8; bit < original.size() * 8; ++bit) {
    auto bytes = original;
    bytes[bit / 8] ^= static_cast<std::byte>(1u << (bit % 8));
    ASSERT_FALSE(load(bytes)) << "bit " << bit << " (byte " << bit / 8 << ")";
  }
}

TEST(SlfBitFlip, WithoutChecksumsPayloadFlipsStillNeverYieldAnInvalidPlane) {
  // What the fuzzer does, deterministically: structure checks and validate() alone.
  for (const auto& original : {golden(), golden_zstd()}) {
    const auto h = format::decode_header(original);
    const std::size_t table_end = h.header_size + std::size_t{h.section_count} * format::kSectionEntrySize;
    for (std::size_t bit = table_end * 8; bit < original.size() * 8; bit += 3) {
      auto bytes = original;
      bytes[bit / 8] ^= static_cast<std::byte>(1u << (bit % 8));
      auto r = load(bytes, {.verify_checksums = false});
      if (r) {
        ASSERT_TRUE(loads_valid(r)) << "bit " << bit;
      }
    }
  }
}

TEST(SlfHostile, HugeSectionCount) {
  auto bytes = golden();
  format::put(std::span(bytes), format::header_field::section_count, std::uint32_t{0xFFFFFFFF});
  EXPECT_EQ(failure(bytes), id(Diag::table_out_of_bounds));
}

TEST(SlfHostile, OffsetsPastTheEndOfTheFile) {
  for (std::uint64_t offset : {std::uint64_t{1} << 40, std::uint64_t{0xFFFFFFFFFFFFFFF0ull}}) {
    auto bytes = golden();
    auto e = entry(bytes, 5);
    e.offset = offset;
    set_entry(bytes, 5, e);
    reseal_header(bytes);
    EXPECT_EQ(failure(bytes), id(Diag::section_out_of_bounds)) << offset;
  }
  auto bytes = golden();
  auto e = entry(bytes, 18);
  e.stored_size = e.size = 0xFFFFFFFFFFFFFFFFull; // offset + size overflows
  set_entry(bytes, 18, e);
  reseal_header(bytes);
  EXPECT_EQ(failure(bytes), id(Diag::section_out_of_bounds));
}

TEST(SlfHostile, OverlappingSections) {
  auto bytes = golden();
  auto e = entry(bytes, 3);
  e.offset = entry(bytes, 2).offset;
  set_entry(bytes, 3, e);
  reseal_header(bytes);
  EXPECT_EQ(failure(bytes), id(Diag::section_overlap));
  // Over the header and the table.
  bytes = golden();
  e = entry(bytes, 0);
  e.offset = 0;
  set_entry(bytes, 0, e);
  reseal_header(bytes);
  EXPECT_EQ(failure(bytes), id(Diag::section_overlap));
}

std::vector<std::byte> zstd_frame(std::size_t zeros, bool content_size) {
  const std::vector<std::byte> data(zeros, std::byte{0});
  std::vector<std::byte> out(ZSTD_compressBound(zeros));
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(c, ZSTD_c_contentSizeFlag, content_size ? 1 : 0);
  const std::size_t n = content_size ? ZSTD_compress2(c, out.data(), out.size(), data.data(), data.size()) : 0;
  if (!content_size) {
    // Streaming with no pledged size leaves the content size out of the frame header.
    ZSTD_inBuffer in{data.data(), data.size(), 0};
    ZSTD_outBuffer o{out.data(), out.size(), 0};
    ZSTD_compressStream2(c, &o, &in, ZSTD_e_end);
    out.resize(o.pos);
  } else {
    out.resize(n);
  }
  ZSTD_freeCCtx(c);
  return out;
}

// The golden with the Y dictionary replaced by `stored`, declared as `size` bytes.
std::vector<std::byte> with_zstd_dictionary(std::vector<std::byte> stored, std::uint64_t size) {
  const auto base = golden_zstd();
  auto sections = raw_sections(base);
  const std::size_t i = find_section(base, SectionType::dictionary, 0);
  sections[i].stored = std::move(stored);
  sections[i].entry.size = size;
  return rebuild(format::decode_header(base), std::move(sections));
}

TEST(SlfHostile, ZstdBombs) {
  const std::size_t big = std::size_t{8} << 20;
  const auto frame = zstd_frame(big, true);
  ASSERT_LT(frame.size(), 4096u);
  // Declared small, decompresses large.
  EXPECT_EQ(failure(with_zstd_dictionary(frame, 160)), id(Diag::decompression_failed));
  // Declared large, over the limit: refused before decompressing.
  EXPECT_EQ(failure(with_zstd_dictionary(frame, big), {.max_section_bytes = 1 << 20}), id(Diag::section_too_large));
  // Within the limit: decompresses, then the size is wrong for the plane.
  EXPECT_EQ(failure(with_zstd_dictionary(frame, big)), id(Diag::bad_section_size));
  // No content size in the frame: refused (the size must be known before decompressing).
  EXPECT_EQ(failure(with_zstd_dictionary(zstd_frame(160, false), 160)), id(Diag::decompression_failed));
  // Two frames, or trailing garbage after one.
  auto two = zstd_frame(80, true);
  const auto second = zstd_frame(80, true);
  two.insert(two.end(), second.begin(), second.end());
  EXPECT_EQ(failure(with_zstd_dictionary(two, 80)), id(Diag::decompression_failed));
  // Garbage.
  EXPECT_EQ(failure(with_zstd_dictionary(std::vector<std::byte>(40, std::byte{0x55}), 160)), id(Diag::decompression_failed));
}

TEST(SlfHostile, UnknownRequiredFeatureIsRejected) {
  auto bytes = golden();
  format::put(std::span(bytes), format::header_field::required_features, std::uint64_t{1} << 7);
  reseal_header(bytes);
  EXPECT_EQ(failure(bytes), id(Diag::unknown_required_feature));
}

TEST(SlfHostile, FutureMajorVersionIsRejected) {
  auto bytes = golden();
  format::put(std::span(bytes), format::header_field::major, std::uint16_t{2});
  EXPECT_EQ(failure(bytes), id(Diag::unsupported_version));
  reseal_header(bytes);
  EXPECT_EQ(failure(bytes), id(Diag::unsupported_version));
}

TEST(SlfHostile, UnknownOptionalFeaturesNewerMinorAndUnknownSectionsAreIgnored) {
  auto bytes = golden();
  format::put(std::span(bytes), format::header_field::optional_features, std::uint64_t{1} << 9);
  format::put(std::span(bytes), format::header_field::minor, std::uint16_t{3});
  reseal_header(bytes);
  auto r = load(bytes);
  ASSERT_TRUE(r) << r.error().message();
  expect_same_asset(r.value(), tiny_asset());

  const auto base = golden();
  auto sections = raw_sections(base);
  RawSection extra;
  extra.entry.type = 1000;
  extra.entry.object = 77; // ids of unknown types mean nothing to this reader
  extra.entry.plane = 9;
  extra.stored = std::vector<std::byte>(21, std::byte{0xAB});
  extra.entry.size = 21;
  sections.insert(sections.begin() + 4, extra);
  auto r2 = load(rebuild(format::decode_header(base), sections));
  ASSERT_TRUE(r2) << r2.error().message();
  expect_same_asset(r2.value(), tiny_asset());
}

// Patches a field of the Y plane record and re-seals its checksum.
std::vector<std::byte> patch_plane_info(std::size_t field, auto value, std::uint8_t plane = 0) {
  auto bytes = golden();
  const std::size_t i = find_section(bytes, SectionType::plane_info, plane);
  format::put(std::span(bytes), entry(bytes, i).offset + field, value);
  reseal_section(bytes, i);
  return bytes;
}

TEST(SlfHostile, HugeCountsAreRefusedBeforeAllocating) {
  EXPECT_EQ(failure(patch_plane_info(format::plane_field::n, std::uint64_t{1} << 40)), id(Diag::limit_exceeded));
  EXPECT_EQ(failure(patch_plane_info(format::plane_field::clusters, std::uint32_t{0xFFFFFFFF})), id(Diag::limit_exceeded));
  EXPECT_EQ(failure(patch_plane_info(format::plane_field::layers, std::uint32_t{0xFFFFFFFF})), id(Diag::bad_plane_info));
  EXPECT_EQ(failure(patch_plane_info(format::plane_field::coefficient_total, std::uint64_t{1} << 62)), id(Diag::bad_plane_info));
  EXPECT_EQ(failure(patch_plane_info(format::plane_field::atoms, std::uint32_t{0xFFFFFFFF})), id(Diag::bad_plane_info));
  // Counts that are consistent but need more memory than allowed.
  EXPECT_EQ(failure(golden(), {.max_object_bytes = 1000}), id(Diag::limit_exceeded));
  // Many objects, with no sections for the extra ones.
  auto bytes = golden();
  format::put(std::span(bytes), format::header_field::object_count, std::uint32_t{0xFFFFFFFF});
  reseal_header(bytes);
  EXPECT_EQ(failure(bytes), id(Diag::missing_section));
}

TEST(SlfHostile, InconsistentPlaneRecords) {
  using format::plane_field::m1;
  EXPECT_EQ(failure(patch_plane_info(m1, std::uint16_t{5000})), id(Diag::bad_plane_info));
  EXPECT_EQ(failure(patch_plane_info(m1, std::uint16_t{8})), id(Diag::bad_section_size)); // dictionary no longer fits
  EXPECT_EQ(failure(patch_plane_info(format::plane_field::flags, std::uint8_t{0x80})), id(Diag::bad_plane_info));
  // Cb claims explicit indices: the indices section is missing.
  EXPECT_EQ(failure(patch_plane_info(format::plane_field::flags, std::uint8_t{format::kPlaneUniformCounts}, 1)),
            id(Diag::missing_section));
  // The cluster-means flag is CEOB's: on Cb (CPCA) it is refused, naming it.
  const auto cb_means = patch_plane_info(format::plane_field::flags,
                                         std::uint8_t{format::kPlaneUniformCounts | format::kPlaneImplicitIndices |
                                                      format::kPlaneClusterMeans}, 1);
  EXPECT_EQ(failure(cb_means), id(Diag::bad_plane_info));
  auto cb_file = SlfFile::from_bytes(cb_means, "golden.slf");
  ASSERT_TRUE(cb_file);
  auto cb_load = load_asset(cb_file.value());
  ASSERT_FALSE(cb_load);
  EXPECT_NE(cb_load.error().message().find("cluster-means flag on a CPCA plane"), std::string::npos) << cb_load.error().message();
  // The flag came with 1.2: a file that says it is 1.1 cannot have it.
  auto old_minor = golden();
  format::put(std::span(old_minor), format::header_field::minor, std::uint16_t{1});
  reseal_header(old_minor);
  EXPECT_EQ(failure(old_minor), id(Diag::bad_plane_info));
  // Y without its means flag: the stored means make its dictionary section too long.
  EXPECT_EQ(failure(patch_plane_info(format::plane_field::flags, std::uint8_t{0})), id(Diag::bad_section_size));
  // Y claims uniform counts, which its total contradicts.
  EXPECT_EQ(failure(patch_plane_info(format::plane_field::flags, std::uint8_t{format::kPlaneUniformCounts})),
            id(Diag::bad_plane_info));
  // Y's counts section relabelled as Cb's: Cb (uniform) rules it out.
  auto bytes = golden();
  const std::size_t i = find_section(bytes, SectionType::coefficient_counts, 0);
  auto e = entry(bytes, i);
  e.plane = 1;
  set_entry(bytes, i, e);
  reseal_header(bytes);
  EXPECT_EQ(failure(bytes), id(Diag::unexpected_section));
}

// ---- sample lookup (1.1) ----------------------------------------------------------------

// The golden with the object record patched (placement fields) and re-sealed.
std::vector<std::byte> patch_object_info(std::vector<std::byte> bytes, std::size_t field, auto value) {
  const std::size_t i = find_section(bytes, SectionType::object_info, format::kNoPlane);
  format::put(std::span(bytes), entry(bytes, i).offset + field, value);
  reseal_section(bytes, i);
  return bytes;
}
std::vector<std::byte> as_vertex_placement(std::uint64_t vertices) {
  auto bytes = patch_object_info(golden(), format::object_field::placement, std::uint8_t{1});
  return patch_object_info(std::move(bytes), format::object_field::vertex_count, vertices);
}
std::vector<std::byte> patch_lookup(std::size_t at, std::uint8_t value) {
  auto bytes = golden();
  const std::size_t i = find_section(bytes, SectionType::sample_lookup, format::kNoPlane);
  bytes[entry(bytes, i).offset + at] = std::byte{value};
  reseal_section(bytes, i);
  return bytes;
}

TEST(SlfLookup, AVertexPlacementOfTheSameCountReadsTheSameEntries) {
  auto r = load(as_vertex_placement(8));
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_EQ(r.value().objects[0].placement.kind, PlacementKind::vertex);
  EXPECT_EQ(r.value().objects[0].placement.lookup, std::vector<std::int32_t>(kTinyLookup.begin(), kTinyLookup.end()));
}

TEST(SlfLookup, SizeMustMatchThePlacement) {
  // 9 vertices need 27 bits: 4 bytes, the section holds 3.
  auto r = load(as_vertex_placement(9));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, id(Diag::bad_section_size));
  EXPECT_NE(r.error().message().find("section 7 (object 0 sample lookup)"), std::string::npos) << r.error().message();
  EXPECT_NE(r.error().message().find("9 vertices"), std::string::npos) << r.error().message();
  // A 2x2 grid: 4 entries, 12 bits, 2 bytes.
  EXPECT_EQ(failure(patch_object_info(golden(), format::object_field::height, std::uint32_t{1})), id(Diag::bad_section_size));
  // 7 vertices fit the 3 bytes, but the last (the golden's 8th entry, HRDF 4) is then unused bits.
  EXPECT_EQ(failure(as_vertex_placement(7)), id(Diag::nonzero_padding));
}

TEST(SlfLookup, EntriesMustNameAnHrdfOfTheObject) {
  // Entry 0's 3 bits: 6 = index 5, one past the object's 5 HRDFs; 7 = index 6.
  for (std::uint8_t v : {std::uint8_t{6}, std::uint8_t{7}}) {
    auto bytes = golden();
    const std::size_t i = find_section(bytes, SectionType::sample_lookup, format::kNoPlane);
    const auto first = static_cast<std::uint8_t>(bytes[entry(bytes, i).offset]);
    auto r = load(patch_lookup(0, static_cast<std::uint8_t>((first & ~7u) | v)));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, id(Diag::bad_sample_lookup));
    EXPECT_NE(r.error().message().find("texel (0, 0) names HRDF " + std::to_string(v - 1) + ", the object has 5"), std::string::npos)
        << r.error().message();
  }
}

TEST(SlfLookup, APlacementWithoutEntriesCannotHaveALookup) {
  EXPECT_EQ(failure(patch_object_info(golden(), format::object_field::width, std::uint32_t{0})), id(Diag::bad_sample_lookup));
  EXPECT_EQ(failure(as_vertex_placement(0)), id(Diag::bad_sample_lookup));
}

TEST(SlfLookup, HugePlacementsAreRefusedBeforeAllocating) {
  EXPECT_EQ(failure(as_vertex_placement(std::uint64_t{1} << 40)), id(Diag::limit_exceeded));
  EXPECT_EQ(failure(patch_object_info(patch_object_info(golden(), format::object_field::width, std::uint32_t{0xFFFFFFFF}),
                                      format::object_field::height, std::uint32_t{0xFFFFFFFF})),
            id(Diag::limit_exceeded));
  // Without the lookup section the placement's size means nothing to the reader.
  auto r = load(patch_object_info(to_bytes(kGoldenSlf10), format::object_field::vertex_count, std::uint64_t{1} << 40));
  EXPECT_TRUE(r) << r.error().message();
}

TEST(SlfLookup, IsAnObjectSection) {
  auto bytes = golden();
  const std::size_t i = find_section(bytes, SectionType::sample_lookup, format::kNoPlane);
  auto e = entry(bytes, i);
  e.plane = 0;
  set_entry(bytes, i, e);
  reseal_header(bytes);
  EXPECT_EQ(failure(bytes), id(Diag::bad_section_id));
}

TEST(SlfLookup, AReaderThatSkipsTheSectionSeesNoLookup) {
  // What a 1.0 reader does with it: an unknown type, bounds-checked and skipped.
  auto bytes = golden();
  const std::size_t i = find_section(bytes, SectionType::sample_lookup, format::kNoPlane);
  auto e = entry(bytes, i);
  e.type = 1000;
  set_entry(bytes, i, e);
  reseal_header(bytes);
  auto r = load(bytes);
  ASSERT_TRUE(r) << r.error().message();
  SlfAsset want = tiny_asset();
  want.objects[0].placement.lookup.clear();
  expect_same_asset(r.value(), want);
}

} // namespace
} // namespace slf::testing

namespace slf::testing {
namespace {

// The fuzzer's seed corpus (tests/fuzz, CTest fuzz.seeds): the goldens and a few variants that
// reach deeper paths (an unknown section, a newer minor version, a 1.0 file without a sample
// lookup, a vertex placement's lookup). Disabled in the unit run: CTest's fuzz.seeds runs it
// (--gtest_also_run_disabled_tests) with SLF_FUZZ_CORPUS set.
TEST(SlfFuzzSeeds, DISABLED_Write) {
  const char* dir = std::getenv("SLF_FUZZ_CORPUS");
  ASSERT_NE(dir, nullptr) << "SLF_FUZZ_CORPUS not set (CTest's fuzz.seeds sets it)";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::vector<std::byte>& bytes) {
    std::ofstream(std::filesystem::path(dir) / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  };
  write("golden.slf", golden());
  write("golden_zstd.slf", golden_zstd());
  write("golden_1_0.slf", to_bytes(kGoldenSlf10));
  write("vertex_lookup.slf", as_vertex_placement(8));
  auto minor = golden();
  format::put(std::span(minor), format::header_field::minor, std::uint16_t{format::kMinorVersion + 1});
  reseal_header(minor);
  write("minor.slf", minor);
  auto sections = raw_sections(golden());
  sections.push_back({format::SectionEntry{.type = 99, .size = 5}, std::vector<std::byte>(5, std::byte{1})});
  write("unknown_section.slf", rebuild(format::decode_header(golden()), sections));
}

} // namespace
} // namespace slf::testing
