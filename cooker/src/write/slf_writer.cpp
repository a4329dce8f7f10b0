// SPDX-License-Identifier: Apache-2.0
// The .slf writer (slf_writer.h). Sections go in this order, so that a streamer finds
// everything small first and then reads each object's bulk data in one pass: every object's
// record, then every plane's record and LOD table, then per object its sample lookup (if any)
// and, per plane, the cluster map, exemplar ids, counts, dictionary, coefficient values and
// indices.
#include "slf/cook/write/slf_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>


#include <fmt/format.h>
#include <zstd.h>

#include "slf/cook/write/staged_file.h"
#include "slf/format/slf_format.h"

namespace slf::cook {

using namespace slf::format;

namespace {

struct Section {
  SectionEntry entry;
  std::vector<std::byte> data; // uncompressed
};

std::string plane_where(const SlfObject& o, std::size_t object, int plane) {
  return fmt::format("object {} '{}' plane {}", object, o.name, kPlaneNames[plane]);
}

void check_not_nan(double v, const std::string& where, const char* what) {
  if (std::isnan(v)) throw std::invalid_argument(fmt::format("{}: {} is NaN", where, what));
}

std::uint16_t half_of(float v, const std::string& where, const char* what, std::size_t j) {
  const auto h = exact_half(v);
  if (!h)
    throw std::invalid_argument(fmt::format("{}: {} {} = {} is not exactly representable as fp16 (round it first)", where,
                                            what, j, v));
  return *h;
}

std::vector<std::byte> packed(std::size_t count, unsigned bits, auto&& value_of) {
  std::vector<std::byte> out(static_cast<std::size_t>(*format::packed_bytes(count, bits)), std::byte{0});
  if (bits > 0)
    for (std::size_t i = 0; i < count; ++i) pack_bits(out, i, bits, value_of(i));
  return out;
}

struct PlaneSections {
  std::vector<std::byte> info, lod, cluster_map, exemplars, counts, dictionary, values, indices;
  PlaneLayout layout;
};

PlaneSections encode_plane_sections(const SlfPlane& sp, const std::string& where) {
  const EncodedPlane& e = sp.encoded;
  if (const std::string problem = validate(e); !problem.empty())
    throw std::invalid_argument(fmt::format("{}: {}", where, problem));
  const std::size_t n = e.n();
  std::optional<PlaneInfo> shape = plane_shape(e);
  if (!shape) throw std::invalid_argument(fmt::format("{}: more than 2^32 - 1 clusters or coefficients per HRDF", where));
  check_not_nan(sp.params.epsilon, where, "epsilon");
  check_not_nan(sp.metrics.psnr_eq5, where, "PSNR (Eq. 5)");
  check_not_nan(sp.metrics.psnr, where, "PSNR");
  check_not_nan(sp.metrics.rmse, where, "RMSE");

  PlaneInfo info = *shape;
  const std::uint32_t layers = info.layers;
  info.tau = sp.params.tau;
  info.k = sp.params.k;
  info.t = sp.params.t;
  info.epsilon = sp.params.epsilon;
  info.psnr_eq5 = sp.metrics.psnr_eq5;
  info.psnr = sp.metrics.psnr;
  info.rmse = sp.metrics.rmse;
  info.bytes = sp.metrics.bytes;
  const auto layout = plane_layout(info);
  if (!layout) throw std::invalid_argument(fmt::format("{}: sizes overflow the format's fields", where));

  PlaneSections s;
  s.layout = *layout;
  s.info.resize(kPlaneInfoSize);
  encode_plane_info(info, s.info);

  // Rank-major order: layer r holds coefficient r of every HRDF that has more than r, in HRDF
  // order. order[s] = position in e.coefficients of stream coefficient s.
  std::vector<std::uint32_t> counts(n);
  for (std::size_t i = 0; i < n; ++i) counts[i] = static_cast<std::uint32_t>(e.coefficient_count(i));
  const std::vector<std::uint64_t> starts = layer_starts(counts, layers);
  s.lod.resize(starts.size() * 8);
  for (std::size_t r = 0; r < starts.size(); ++r) put(s.lod, r * 8, starts[r]);
  std::vector<std::size_t> order(e.coefficients.size());
  {
    std::vector<std::uint64_t> cursor(starts.begin(), starts.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t r = 0; r < e.coefficient_count(i); ++r)
        order[static_cast<std::size_t>(cursor[r]++)] = static_cast<std::size_t>(e.coefficient_offset[i] + r);
  }

  s.cluster_map = packed(n, s.layout.cluster_bits, [&](std::size_t i) { return e.cluster_of[i]; });
  if (s.layout.has_exemplars)
    s.exemplars = packed(n, s.layout.exemplar_bits, [&](std::size_t i) { return std::uint32_t{e.exemplar_of[i]}; });
  if (s.layout.has_counts)
    s.counts = packed(n, s.layout.count_bits, [&](std::size_t i) { return counts[i]; });
  // A CEOB plane whose means are all zero stores none (format::kPlaneClusterMeans).
  const std::uint64_t per_cluster = s.layout.dictionary_floats, gap = s.layout.stored_mean_gap;
  s.dictionary.resize(static_cast<std::size_t>(s.layout.dictionary));
  for (std::size_t c = 0, out = 0; c < e.clusters(); ++c)
    for (std::uint64_t f = gap; f < per_cluster; ++f, ++out) {
      const std::size_t j = static_cast<std::size_t>(c * per_cluster + f);
      put(s.dictionary, 2 * out, half_of(e.dictionary[j], where, "dictionary value", j));
    }
  s.values.resize(order.size() * 2);
  for (std::size_t j = 0; j < order.size(); ++j)
    put(s.values, 2 * j, half_of(e.coefficients[order[j]].value, where, "coefficient", order[j]));
  if (s.layout.has_indices) {
    const bool ceob = e.method == Method::ceob;
    s.indices = packed(order.size(), s.layout.index_bits, [&](std::size_t j) {
      const std::uint32_t index = e.coefficients[order[j]].index;
      return ceob ? (ceob_row(index) << s.layout.col_bits) | ceob_col(index) : index;
    });
  }
  return s;
}

// The sample lookup section: every entry checked against the placement and the planes' n.
std::vector<std::byte> encode_lookup(const SlfObject& obj, const ObjectInfo& info, const std::string& where) {
  const std::vector<std::int32_t>& lookup = obj.placement.lookup;
  const std::uint64_t n = obj.planes[0].encoded.n();
  if (obj.planes[1].encoded.n() != n || obj.planes[2].encoded.n() != n)
    throw std::invalid_argument(fmt::format("{}: sample lookup: the planes hold {}, {} and {} HRDFs, a lookup needs one count",
                                            where, n, obj.planes[1].encoded.n(), obj.planes[2].encoded.n()));
  if (n > kMaxLookupHrdfs)
    throw std::invalid_argument(fmt::format("{}: sample lookup: {} HRDFs, more than a lookup can index", where, n));
  const std::uint64_t entries = lookup_entries(info);
  if (lookup.size() != entries)
    throw std::invalid_argument(
        fmt::format("{}: sample lookup has {} entries, the placement ({}) needs {}", where, lookup.size(),
                    obj.placement.kind == PlacementKind::texel_grid
                        ? fmt::format("texel grid {}x{}", obj.placement.width, obj.placement.height)
                        : fmt::format("{} vertices", obj.placement.vertex_count),
                    entries));
  for (std::size_t i = 0; i < lookup.size(); ++i)
    if (lookup[i] < -1 || static_cast<std::int64_t>(lookup[i]) >= static_cast<std::int64_t>(n))
      throw std::invalid_argument(
          fmt::format("{}: sample lookup entry {} is {}, outside [-1, {}) (the object's HRDFs)", where, i, lookup[i], n));
  return packed(lookup.size(), lookup_bits(n), [&](std::size_t i) { return static_cast<std::uint32_t>(lookup[i] + 1); });
}

std::vector<std::byte> zstd_compress(std::span<const std::byte> data, int level) {
  ZSTD_CCtx* ctx = ZSTD_createCCtx();
  if (!ctx) throw std::runtime_error("zstd: cannot allocate a compression context");
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_compressionLevel, level);
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_contentSizeFlag, 1); // the reader requires it
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_checksumFlag, 0);    // the section checksum covers it
  ZSTD_CCtx_setParameter(ctx, ZSTD_c_dictIDFlag, 0);
  std::vector<std::byte> out(ZSTD_compressBound(data.size()));
  const std::size_t got = ZSTD_compress2(ctx, out.data(), out.size(), data.data(), data.size());
  ZSTD_freeCCtx(ctx);
  if (ZSTD_isError(got)) throw std::runtime_error(fmt::format("zstd: {}", ZSTD_getErrorName(got)));
  out.resize(got);
  return out;
}

std::uint64_t align_up(std::uint64_t v) { return (v + kAlignment - 1) / kAlignment * kAlignment; }

} // namespace

std::vector<std::byte> serialize_slf(const SlfAsset& asset, const SlfWriteOptions& options) {
  if (asset.objects.size() > UINT32_MAX) throw std::invalid_argument("more than 2^32 - 1 objects");
  if (options.zstd_level < 1 || options.zstd_level > ZSTD_maxCLevel())
    throw std::invalid_argument(fmt::format("zstd level {} outside 1..{}", options.zstd_level, ZSTD_maxCLevel()));

  std::vector<Section> info_sections, bulk_sections;
  auto add = [](std::vector<Section>& to, SectionType type, std::size_t object, std::uint8_t plane, std::vector<std::byte> data) {
    Section s;
    s.entry.type = static_cast<std::uint32_t>(type);
    s.entry.object = static_cast<std::uint32_t>(object);
    s.entry.plane = plane;
    s.data = std::move(data);
    to.push_back(std::move(s));
  };
  std::vector<Section> object_sections;
  for (std::size_t o = 0; o < asset.objects.size(); ++o) {
    const SlfObject& obj = asset.objects[o];
    const std::string where = fmt::format("object {} '{}'", o, obj.name);
    if (obj.name.size() > UINT32_MAX) throw std::invalid_argument(fmt::format("object {}: name too long", o));
    if (static_cast<int>(obj.placement.kind) >= kPlacementKindCount)
      throw std::invalid_argument(fmt::format("{}: unknown placement kind {}", where, static_cast<int>(obj.placement.kind)));
    check_not_nan(obj.bake.peak, where, "peak");
    check_not_nan(obj.rgb.psnr_eq5, where, "RGB PSNR (Eq. 5)");
    check_not_nan(obj.rgb.psnr, where, "RGB PSNR");
    check_not_nan(obj.rgb.rmse, where, "RGB RMSE");
    ObjectInfo info;
    info.name_length = static_cast<std::uint32_t>(obj.name.size());
    info.placement = static_cast<std::uint8_t>(obj.placement.kind);
    info.width = obj.placement.width;
    info.height = obj.placement.height;
    info.vertex_count = obj.placement.vertex_count;
    info.uv_set = obj.placement.uv_set;
    info.bake_m1 = obj.bake.m1;
    info.bake_m2 = obj.bake.m2;
    info.spp = obj.bake.spp;
    info.seed = obj.bake.seed;
    info.peak = obj.bake.peak;
    info.rgb_psnr_eq5 = obj.rgb.psnr_eq5;
    info.rgb_psnr = obj.rgb.psnr;
    info.rgb_rmse = obj.rgb.rmse;
    std::vector<std::byte> record(kObjectInfoSize + obj.name.size(), std::byte{0});
    encode_object_info(info, record);
    std::memcpy(record.data() + kObjectInfoSize, obj.name.data(), obj.name.size());
    add(object_sections, SectionType::object_info, o, kNoPlane, std::move(record));
    if (!obj.placement.lookup.empty())
      add(bulk_sections, SectionType::sample_lookup, o, kNoPlane, encode_lookup(obj, info, where));

    for (int p = 0; p < 3; ++p) {
      PlaneSections s = encode_plane_sections(obj.planes[p], plane_where(obj, o, p));
      const auto plane = static_cast<std::uint8_t>(p);
      add(info_sections, SectionType::plane_info, o, plane, std::move(s.info));
      add(info_sections, SectionType::lod_table, o, plane, std::move(s.lod));
      add(bulk_sections, SectionType::cluster_map, o, plane, std::move(s.cluster_map));
      if (s.layout.has_exemplars) add(bulk_sections, SectionType::exemplars, o, plane, std::move(s.exemplars));
      if (s.layout.has_counts) add(bulk_sections, SectionType::coefficient_counts, o, plane, std::move(s.counts));
      add(bulk_sections, SectionType::dictionary, o, plane, std::move(s.dictionary));
      add(bulk_sections, SectionType::coefficient_values, o, plane, std::move(s.values));
      if (s.layout.has_indices) add(bulk_sections, SectionType::coefficient_indices, o, plane, std::move(s.indices));
    }
  }
  std::vector<Section> sections = std::move(object_sections);
  for (auto* group : {&info_sections, &bulk_sections})
    for (Section& s : *group) sections.push_back(std::move(s));
  if (sections.size() > UINT32_MAX) throw std::invalid_argument("more than 2^32 - 1 sections");

  // Compression, then the layout.
  std::vector<std::vector<std::byte>> stored(sections.size());
  Header header;
  for (std::size_t i = 0; i < sections.size(); ++i) {
    Section& s = sections[i];
    s.entry.size = s.data.size();
    bool use_zstd = false;
    const bool gpu_payload = s.entry.type == static_cast<std::uint32_t>(SectionType::dictionary) ||
                             s.entry.type == static_cast<std::uint32_t>(SectionType::coefficient_values);
    const bool try_zstd = options.compression == SectionCompression::zstd ||
                          (options.compression == SectionCompression::automatic && !gpu_payload);
    if (try_zstd && !s.data.empty()) {
      std::vector<std::byte> z = zstd_compress(s.data, options.zstd_level);
      use_zstd = options.compression == SectionCompression::zstd ||
                 static_cast<double>(z.size()) <= (1.0 - kAutomaticMinSaving) * static_cast<double>(s.data.size());
      if (use_zstd) stored[i] = std::move(z);
    }
    if (use_zstd) {
      s.entry.compression = Compression::zstd;
      header.required_features |= kFeatureZstd;
    } else {
      stored[i] = std::move(s.data);
    }
    s.entry.stored_size = stored[i].size();
    s.entry.checksum = checksum(stored[i]);
  }
  const std::uint64_t table_end = kHeaderSize + sections.size() * kSectionEntrySize;
  std::uint64_t end = table_end;
  for (std::size_t i = 0; i < sections.size(); ++i) {
    sections[i].entry.offset = align_up(end);
    end = sections[i].entry.offset + sections[i].entry.stored_size;
  }
  header.file_size = end;
  header.section_count = static_cast<std::uint32_t>(sections.size());
  header.object_count = static_cast<std::uint32_t>(asset.objects.size());

  std::vector<std::byte> file(static_cast<std::size_t>(end), std::byte{0});
  for (std::size_t i = 0; i < sections.size(); ++i) {
    encode_section_entry(sections[i].entry, std::span(file).subspan(kHeaderSize + i * kSectionEntrySize, kSectionEntrySize));
    std::copy(stored[i].begin(), stored[i].end(), file.begin() + static_cast<std::ptrdiff_t>(sections[i].entry.offset));
  }
  encode_header(header, file);
  header.checksum = header_checksum(std::span(file).first(static_cast<std::size_t>(table_end)));
  encode_header(header, file);
  return file;
}

void write_slf(const std::filesystem::path& path, const SlfAsset& asset, const SlfWriteOptions& options) {
  const std::vector<std::byte> bytes = serialize_slf(asset, options);
  write_file_atomically(path, bytes);
}

SlfObject make_slf_object(std::string name, const EncodedObject& encoded, const ObjectEncodeParams& params,
                          const Placement& placement, const BakeInfo& bake) {
  SlfObject o;
  o.name = std::move(name);
  o.placement = placement;
  o.bake = bake;
  for (int p = 0; p < 3; ++p) {
    SlfPlane& sp = o.planes[p];
    sp.encoded = encoded.planes[p];
    const CodecParams& c = params.planes[p].codec;
    sp.params = {static_cast<std::uint32_t>(params.clusters), c.k, c.t, c.epsilon};
    sp.metrics = {encoded.metrics[p].psnr_eq5, encoded.metrics[p].psnr, encoded.metrics[p].rmse, encoded.bytes[p]};
  }
  o.rgb = {encoded.rgb.psnr_eq5, encoded.rgb.psnr, encoded.rgb.rmse, encoded.total_bytes()};
  return o;
}

} // namespace slf::cook
