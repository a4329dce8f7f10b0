// SPDX-License-Identifier: Apache-2.0
// libFuzzer target for the .slf reader: any bytes must give an Error or an asset whose planes
// pass validate() and decode without faults (under ASan and UBSan), and whose sample lookups
// name only the object's HRDFs. Each input runs twice:
// with checksums off, so that mutations reach the structure checks behind them, and on, as
// shipped. Limits are small so that a hostile size is refused, not allocated.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "slf/decode/decode.h"
#include "slf/format/slf_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  for (bool verify : {false, true}) {
    const slf::ReadOptions options{.max_section_bytes = 1u << 20, .max_object_bytes = 64u << 20, .verify_checksums = verify};
    auto file = slf::SlfFile::from_bytes(bytes, "fuzz.slf", options);
    if (!file) continue;
    (void)slf::validate_file(file.value());
    for (std::size_t i = 0; i < file.value().sections().size(); ++i) (void)file.value().section_data(i);
    auto asset = slf::load_asset(file.value());
    if (!asset) continue;
    std::vector<float> out;
    for (const slf::SlfObject& o : asset.value().objects) {
      // A sample lookup the loader accepted indexes only the object's HRDFs (or is -1).
      for (const std::int32_t v : o.placement.lookup)
        if (v < -1 || static_cast<std::uint64_t>(v + 1) > o.planes[0].encoded.n()) std::abort();
      for (const slf::SlfPlane& p : o.planes) {
        if (!slf::validate(p.encoded).empty()) std::abort(); // the loader let an invalid plane through
        out.resize(static_cast<std::size_t>(p.encoded.full_m1()) * static_cast<std::size_t>(p.encoded.full_m2()));
        for (std::size_t i = 0; i < p.encoded.n() && i < 16; ++i) slf::decode_hrdf(p.encoded, i, out);
      }
    }
  }
  return 0;
}
