// SPDX-License-Identifier: Apache-2.0
// Loading objects of an open .slf file (slf_reader.h): every record and section of an object
// checked against the others, then decoded into the in-memory asset.
#include "slf/format/slf_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "reader_detail.h"
#include "slf/core/raw_slf.h"

namespace slf {

using namespace format;
using detail::is_known_section;
using detail::is_plane_section;
using detail::make_error;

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
    if ((p.flags & kPlaneClusterMeans) != 0 && p.method != static_cast<std::uint8_t>(Method::ceob))
      return bad(plane_field::flags, fmt::format("the cluster-means flag on a {} plane (CEOB only)",
                                                 method_traits(static_cast<Method>(p.method)).display_name));
    if ((p.flags & kPlaneClusterMeans) != 0 && f_.header().minor < 2)
      return bad(plane_field::flags, fmt::format("the cluster-means flag in a format 1.{} file (it came with 1.2)",
                                                 f_.header().minor));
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
    // A CEOB plane stored without its means gets them back as zeros (kPlaneClusterMeans).
    e.dictionary.assign(static_cast<std::size_t>(l.dictionary_floats * p.clusters), 0.0f);
    const std::uint64_t stored = l.dictionary_floats - l.stored_mean_gap;
    for (std::size_t c = 0, j = 0; c < p.clusters; ++c)
      for (std::uint64_t f = 0; f < stored; ++f, ++j)
        e.dictionary[c * l.dictionary_floats + l.stored_mean_gap + f] = half_value(get<std::uint16_t>(dict.value().bytes, 2 * j));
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

} // namespace slf
