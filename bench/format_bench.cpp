// SPDX-License-Identifier: Apache-2.0
// slf-format-bench: the numbers in docs/format.md ("Measured sizes"): a Figure 4 object
// (make_fig4_sphere defaults: 1024 HRDFs, 32x16) encoded with CEOB and CPCA at the paper's
// per-plane settings, each section type's bytes stored raw vs zstd. A measurement that prints
// a table, not a test.
#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "slf/cook/eval/synthetic_fig4.h"
#include "slf/cook/write/slf_writer.h"
#include "slf/format/slf_reader.h"

using namespace slf;
using namespace slf::cook;

int main() {
  const RawSlf slf = make_fig4_sphere({});
  for (Method method : {Method::ceob, Method::cpca}) {
    ObjectEncodeParams params;
    params.method = method;
    if (method == Method::cpca)
      for (auto& p : params.planes) p.codec.k = p.codec.t; // CPCA: t components, as at equal coefficients
    const EncodedObject e = encode_object(slf, params);
    SlfAsset asset;
    asset.objects.push_back(make_slf_object(slf.name, e, params, {PlacementKind::vertex, 0, 0, slf.n, 0, {}}, {32, 16, 0, 1, slf.peak}));
    const auto raw = serialize_slf(asset, {.compression = SectionCompression::none});
    const auto z = serialize_slf(asset, {.compression = SectionCompression::zstd});
    const auto aut = serialize_slf(asset);
    auto fr = SlfFile::from_bytes(raw, "raw");
    auto fz = SlfFile::from_bytes(z, "zstd");
    if (!fr || !fz) {
      fmt::print(stderr, "slf-format-bench: the writer's own output does not read back\n");
      return 4;
    }
    std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> by_type;
    for (std::size_t i = 0; i < fr.value().sections().size(); ++i) {
      auto& t = by_type[std::string(format::section_type_name(fr.value().sections()[i].type))];
      t.first += fr.value().sections()[i].stored_size;
      t.second += fz.value().sections()[i].stored_size;
    }
    fmt::print("{} (codec byte_cost {} = {} + {} + {}; fp16 raw HRDFs {}; PSNR Eq.5 Y {:.2f}):\n", method_name(method),
               e.total_bytes(), e.bytes[0], e.bytes[1], e.bytes[2], raw_bytes_fp16(slf), e.metrics[0].psnr_eq5);
    for (const auto& [name, sz] : by_type)
      fmt::print("  {:<20} raw {:>8}  zstd {:>8}  ({:+.1f}%)\n", name, sz.first, sz.second,
                 sz.first ? 100.0 * (static_cast<double>(sz.second) - static_cast<double>(sz.first)) / static_cast<double>(sz.first) : 0.0);
    fmt::print("  file: none {}  zstd {}  automatic {}\n", raw.size(), z.size(), aut.size());
  }
  return 0;
}
