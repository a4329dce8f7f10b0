// SPDX-License-Identifier: Apache-2.0
// The writer: lossless round trips of real encodings (every method, subsampled chroma, every
// compression mode), determinism, refusal of what cannot be stored exactly, and atomic writes.
#include "slf/cook/write/slf_writer.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <csignal>
#include <sys/resource.h>
#include <unistd.h>

#include "slf/cook/encode/codec_registry.h"
#include "slf/cook/eval/synthetic_fig4.h"
#include "slf/decode/decode.h"
#include "slf/format/slf_reader.h"
#include "runtime/format/slf_test_util.h"

namespace slf::testing {
namespace {

using namespace slf::cook;

std::filesystem::path work_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(SLF_TEST_WORK_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

const RawSlf& small_sphere() {
  static const RawSlf slf = make_fig4_sphere({.roughness = 0.05, .spatial = 7, .m1 = 8, .m2 = 8, .cell_samples = 1,
                                              .light_samples = 2, .threads = 1});
  return slf;
}

// Placements of the small sphere's n HRDFs with a sample lookup. Vertex: n + 3 vertices, three
// unused (-1), the HRDFs in reverse order. Texel grid: a 9 x 8 grid (more texels than HRDFs),
// every HRDF on one texel and the others uncovered (-1), as ObjectSamples::lookup has them.
Placement vertex_lookup(std::size_t n) {
  Placement p{PlacementKind::vertex, 0, 0, n + 3, 0, {}};
  for (std::size_t i = 0; i < n; ++i) p.lookup.push_back(static_cast<std::int32_t>(n - 1 - i));
  p.lookup.insert(p.lookup.begin() + 2, -1);
  p.lookup.insert(p.lookup.begin() + 5, -1);
  p.lookup.push_back(-1);
  return p;
}
Placement texel_lookup(std::size_t n) {
  Placement p{PlacementKind::texel_grid, 9, 8, 0, 1, std::vector<std::int32_t>(72, -1)};
  for (std::size_t i = 0; i < n; ++i) p.lookup[(i * 5 + 1) % 72] = static_cast<std::int32_t>(i); // 5 and 72 coprime
  return p;
}

SlfObject encode_object(Method method, bool subsample_chroma, Placement placement = {}) {
  ObjectEncodeParams params;
  params.method = method;
  params.clusters = 2;
  for (auto& p : params.planes) {
    p.codec.k = 4;
    p.codec.t = 4;
    p.codec.epsilon = method == Method::ceob ? 0.002 : 0.0; // CEOB: per-HRDF counts vary
  }
  params.planes[1].subsample_2x = params.planes[2].subsample_2x = subsample_chroma;
  params.options.threads = 1;
  const EncodedObject e = encode_object(small_sphere(), params);
  if (placement == Placement{}) placement = {PlacementKind::vertex, 0, 0, small_sphere().n, 0, {}};
  return make_slf_object(fmt::format("sphere_{}", method_name(method)), e, params, placement,
                         {8, 8, 4, 1, small_sphere().peak});
}

void expect_decodes_identically(const SlfAsset& a, const SlfAsset& b) {
  for (std::size_t o = 0; o < a.objects.size(); ++o)
    for (int p = 0; p < 3; ++p) {
      const EncodedPlane& x = a.objects[o].planes[p].encoded;
      const EncodedPlane& y = b.objects[o].planes[p].encoded;
      std::vector<float> u(static_cast<std::size_t>(x.full_m1() * x.full_m2())), v(u.size());
      for (std::size_t i = 0; i < x.n(); ++i) {
        decode_hrdf(x, i, u);
        decode_hrdf(y, i, v);
        ASSERT_EQ(u, v) << "object " << o << " plane " << p << " HRDF " << i;
      }
    }
}

class SlfRoundTrip : public ::testing::TestWithParam<Method> {};

TEST_P(SlfRoundTrip, WriteThenReadIsLossless) {
  SlfAsset asset;
  asset.objects.push_back(encode_object(GetParam(), false));
  asset.objects.push_back(encode_object(GetParam(), true)); // subsampled chroma
  asset.objects.push_back(encode_object(GetParam(), false, vertex_lookup(small_sphere().n)));
  asset.objects.push_back(encode_object(GetParam(), true, texel_lookup(small_sphere().n)));
  const auto path = work_dir(fmt::format("roundtrip_{}", method_name(GetParam()))) / "asset.slf";
  write_slf(path, asset);
  auto back = load_asset(path);
  ASSERT_TRUE(back) << back.error().message();
  expect_same_asset(back.value(), asset);
  expect_decodes_identically(back.value(), asset);
  EXPECT_TRUE(validate_file(path).empty());
}

// What the codec reports as a plane's bytes is exactly what the writer stores for it: the
// plane's sections, uncompressed, summed from the written file's own section table.
TEST_P(SlfRoundTrip, ByteCostIsWhatTheWriterWrites) {
  SlfAsset asset;
  asset.objects.push_back(encode_object(GetParam(), false));
  asset.objects.push_back(encode_object(GetParam(), true));
  const std::vector<std::byte> bytes = serialize_slf(asset, {.compression = SectionCompression::none});
  auto file = SlfFile::from_bytes(bytes, "byte_cost.slf");
  ASSERT_TRUE(file) << file.error().message();
  for (std::uint32_t o = 0; o < asset.objects.size(); ++o)
    for (std::uint8_t plane = 0; plane < 3; ++plane) {
      std::uint64_t written = 0;
      for (const format::SectionEntry& e : file.value().sections())
        if (e.object == o && e.plane == plane && e.type != static_cast<std::uint32_t>(format::SectionType::plane_info))
          written += e.size;
      const EncodedPlane& encoded = asset.objects[o].planes[plane].encoded;
      EXPECT_EQ(codec_for(GetParam()).byte_cost(encoded), written) << "object " << o << " plane " << int{plane};
      EXPECT_EQ(asset.objects[o].planes[plane].metrics.bytes, written); // what the record and report say
    }
}

INSTANTIATE_TEST_SUITE_P(SlfEveryMethod, SlfRoundTrip,
                         ::testing::ValuesIn([] {
                           std::vector<Method> all;
                           for (const MethodTraits& t : method_table()) all.push_back(t.method);
                           return all;
                         }()),
                         [](const auto& info) { return std::string(method_name(info.param)); });

TEST(SlfWriter, EveryCompressionModeReadsBackTheSameAsset) {
  SlfAsset asset;
  asset.objects.push_back(encode_object(Method::ceob, true));
  for (auto mode : {SectionCompression::none, SectionCompression::zstd, SectionCompression::automatic}) {
    const auto bytes = serialize_slf(asset, {.compression = mode});
    auto file = SlfFile::from_bytes(bytes, "mem.slf");
    ASSERT_TRUE(file) << file.error().message();
    const bool any_zstd = (file.value().header().required_features & format::kFeatureZstd) != 0;
    EXPECT_EQ(any_zstd, mode != SectionCompression::none);
    auto back = load_asset(file.value());
    ASSERT_TRUE(back) << back.error().message();
    expect_same_asset(back.value(), asset);
  }
}

TEST(SlfWriterLookup, TexelAndVertexLookupsRoundTripInEveryCompressionMode) {
  SlfAsset asset;
  asset.objects.push_back(encode_object(Method::ceob, false, texel_lookup(small_sphere().n)));
  asset.objects.push_back(encode_object(Method::cpca, false, vertex_lookup(small_sphere().n)));
  asset.objects.push_back(encode_object(Method::sh, false)); // none
  for (auto mode : {SectionCompression::none, SectionCompression::zstd, SectionCompression::automatic}) {
    const auto bytes = serialize_slf(asset, {.compression = mode});
    auto file = SlfFile::from_bytes(bytes, "mem.slf");
    ASSERT_TRUE(file) << file.error().message();
    EXPECT_EQ(file.value().header().minor, format::kMinorVersion);
    EXPECT_TRUE(file.value().find(format::SectionType::sample_lookup, 0, format::kNoPlane));
    EXPECT_TRUE(file.value().find(format::SectionType::sample_lookup, 1, format::kNoPlane));
    EXPECT_FALSE(file.value().find(format::SectionType::sample_lookup, 2, format::kNoPlane)) << "written only when non-empty";
    auto back = load_asset(file.value());
    ASSERT_TRUE(back) << back.error().message();
    expect_same_asset(back.value(), asset);
    EXPECT_EQ(back.value().objects[0].placement, asset.objects[0].placement);
    EXPECT_EQ(back.value().objects[1].placement.lookup, vertex_lookup(small_sphere().n).lookup);
    EXPECT_TRUE(back.value().objects[2].placement.lookup.empty());
    EXPECT_TRUE(validate_file(file.value()).empty());
  }
}

TEST(SlfWriterLookup, PackedAtTheWidthOfNPlusOne) {
  // 49 HRDFs + none: 6 bits; 72 texels: 54 bytes. Sections are in table order: the lookup
  // comes right before the object's first cluster map.
  ASSERT_EQ(small_sphere().n, 49u);
  SlfAsset asset;
  asset.objects.push_back(encode_object(Method::cpca, false, texel_lookup(small_sphere().n)));
  const auto bytes = serialize_slf(asset, {.compression = SectionCompression::none});
  auto file = SlfFile::from_bytes(bytes, "mem.slf");
  ASSERT_TRUE(file);
  const auto i = file.value().find(format::SectionType::sample_lookup, 0, format::kNoPlane);
  ASSERT_TRUE(i);
  EXPECT_EQ(file.value().sections()[*i].size, 54u);
  EXPECT_EQ(file.value().find(format::SectionType::cluster_map, 0, 0), *i + 1);
  const auto view = file.value().section(*i);
  ASSERT_TRUE(view);
  const auto& lookup = asset.objects[0].placement.lookup;
  for (std::size_t t = 0; t < lookup.size(); ++t)
    EXPECT_EQ(static_cast<std::int32_t>(format::unpack_bits(view.value(), t, 6)) - 1, lookup[t]) << "texel " << t;
}

TEST(SlfWriterLookup, AutomaticCompressionPacksALargelyUncoveredGrid) {
  SlfAsset a = tiny_asset();
  Placement& p = a.objects[0].placement;
  p.width = p.height = 64; // 4096 texels, 5 covered
  p.lookup.assign(4096, -1);
  for (std::int32_t i = 0; i < 5; ++i) p.lookup[static_cast<std::size_t>(1000 + 3 * i)] = i;
  const auto bytes = serialize_slf(a);
  auto file = SlfFile::from_bytes(bytes, "mem.slf");
  ASSERT_TRUE(file);
  const auto i = file.value().find(format::SectionType::sample_lookup, 0, format::kNoPlane);
  ASSERT_TRUE(i);
  EXPECT_EQ(file.value().sections()[*i].compression, format::Compression::zstd);
  EXPECT_EQ(file.value().sections()[*i].size, 4096u * 3 / 8);
  auto back = load_asset(file.value());
  ASSERT_TRUE(back) << back.error().message();
  expect_same_asset(back.value(), a);
}

TEST(SlfWriterLookup, RefusesALookupThatDoesNotFit) {
  auto refused = [](const SlfAsset& a, const std::string& what) {
    try {
      serialize_slf(a);
      ADD_FAILURE() << "expected std::invalid_argument for " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  SlfAsset a = tiny_asset();
  a.objects[0].placement.lookup.pop_back();
  refused(a, "object 0 'tiny': sample lookup has 7 entries, the placement (texel grid 4x2) needs 8");
  a = tiny_asset();
  a.objects[0].placement.kind = PlacementKind::vertex;
  a.objects[0].placement.vertex_count = 9;
  refused(a, "object 0 'tiny': sample lookup has 8 entries, the placement (9 vertices) needs 9");
  a = tiny_asset();
  a.objects[0].placement.lookup[3] = 5;
  refused(a, "object 0 'tiny': sample lookup entry 3 is 5, outside [-1, 5)");
  a = tiny_asset();
  a.objects[0].placement.lookup[6] = -2;
  refused(a, "object 0 'tiny': sample lookup entry 6 is -2, outside [-1, 5)");
  a = tiny_asset();
  a.objects[0].planes[2].encoded.cluster_of.push_back(0); // Cr with a sixth HRDF
  refused(a, "object 0 'tiny': sample lookup: the planes hold 5, 5 and 6 HRDFs");
  // The same asset without a lookup is the format's business no longer (the plane is invalid).
  a.objects[0].placement.lookup.clear();
  EXPECT_THROW(serialize_slf(a), std::invalid_argument);
  // A vertex placement of the same count stores the same entries.
  a = tiny_asset();
  a.objects[0].placement.kind = PlacementKind::vertex;
  a.objects[0].placement.vertex_count = 8;
  auto back = load_asset(SlfFile::from_bytes(serialize_slf(a), "v.slf").value());
  ASSERT_TRUE(back) << back.error().message();
  expect_same_asset(back.value(), a);
}

TEST(SlfWriter, IsDeterministic) {
  SlfAsset asset;
  asset.objects.push_back(encode_object(Method::cpca, false));
  const SlfAsset copy = asset;
  EXPECT_EQ(serialize_slf(asset), serialize_slf(copy));
  EXPECT_EQ(serialize_slf(asset, {.compression = SectionCompression::zstd}),
            serialize_slf(copy, {.compression = SectionCompression::zstd}));
}

TEST(SlfWriter, RefusesWhatItCannotStoreExactly) {
  SlfAsset a = tiny_asset();
  a.objects[0].planes[1].encoded.coefficients[3].value = 1.0f / 3.0f;
  try {
    serialize_slf(a);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("object 0 'tiny' plane Cb: coefficient 3"), std::string::npos) << e.what();
  }
  a = tiny_asset();
  a.objects[0].planes[0].encoded.cluster_of[0] = 9;
  EXPECT_THROW(serialize_slf(a), std::invalid_argument);
  a = tiny_asset();
  a.objects[0].planes[2].metrics.psnr = std::nan("");
  EXPECT_THROW(serialize_slf(a), std::invalid_argument);
  a = tiny_asset();
  a.objects[0].placement.kind = static_cast<PlacementKind>(7);
  EXPECT_THROW(serialize_slf(a), std::invalid_argument);
  EXPECT_THROW(serialize_slf(tiny_asset(), {.zstd_level = 99}), std::invalid_argument);
}

TEST(SlfWriter, StoresInfinitePsnrOfExactPlanes) {
  SlfAsset a = tiny_asset();
  a.objects[0].planes[0].metrics.psnr_eq5 = INFINITY;
  const auto bytes = serialize_slf(a);
  auto back = load_asset(SlfFile::from_bytes(bytes, "inf.slf").value());
  ASSERT_TRUE(back);
  EXPECT_TRUE(std::isinf(back.value().objects[0].planes[0].metrics.psnr_eq5));
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t entries(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()));
}

TEST(SlfWriterAtomic, ReplacesAnExistingFileWhole) {
  const auto dir = work_dir("atomic_replace");
  const auto path = dir / "a.slf";
  std::ofstream(path) << "old contents";
  write_slf(path, tiny_asset());
  EXPECT_EQ(entries(dir), 1u) << "no temporary left behind";
  auto back = load_asset(path);
  ASSERT_TRUE(back) << back.error().message();
  expect_same_asset(back.value(), tiny_asset());
}

TEST(SlfWriterAtomic, RenameOntoADirectoryLeavesItIntact) {
  const auto dir = work_dir("atomic_dir");
  const auto target = dir / "asset.slf";
  std::filesystem::create_directories(target / "inside");
  EXPECT_THROW(write_slf(target, tiny_asset()), std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_directory(target / "inside"));
  EXPECT_EQ(entries(dir), 1u) << "the temporary is removed";
}

// A write that fails part-way (here: the file-size limit, as a full disk would) leaves the
// existing file whole and no temporary behind. The limit stops root as well as anyone, unlike
// a read-only folder, so this runs in CI too.
TEST(SlfWriterAtomic, AFailedWriteLeavesTheExistingFileIntact) {
  const auto dir = work_dir("atomic_full");
  const auto path = dir / "a.slf";
  std::ofstream(path) << "old contents";
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN); // write() then fails with EFBIG
  rlimit tiny = saved;
  tiny.rlim_cur = 64; // smaller than any asset
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &tiny), 0);
  std::string error;
  try {
    write_slf(path, tiny_asset());
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(error.rfind(path.string() + ": cannot write", 0), 0u) << error;
  EXPECT_EQ(read_file(path), "old contents");
  EXPECT_EQ(entries(dir), 1u) << "the temporary is removed";
  EXPECT_THROW(write_slf(dir / "missing" / "a.slf", tiny_asset()), std::runtime_error);
}

TEST(SlfWriterAtomic, InvalidAssetTouchesNothing) {
  const auto dir = work_dir("atomic_invalid");
  const auto path = dir / "a.slf";
  std::ofstream(path) << "old contents";
  SlfAsset a = tiny_asset();
  a.objects[0].planes[0].encoded.dictionary[0] = 0.1f; // not an fp16 value
  EXPECT_THROW(write_slf(path, a), std::invalid_argument);
  EXPECT_EQ(read_file(path), "old contents");
  EXPECT_EQ(entries(dir), 1u);
}

} // namespace
} // namespace slf::testing
