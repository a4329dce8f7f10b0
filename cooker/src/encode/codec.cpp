#include "slf/cook/encode/codec.h"

#include <bit>

namespace slf::cook {

unsigned index_bits(std::uint64_t count) {
  return count <= 1 ? 0u : static_cast<unsigned>(std::bit_width(count - 1));
}

std::size_t packed_bytes(std::size_t count, unsigned bits) {
  return (count * bits + 7) / 8;
}

std::size_t cluster_id_bytes(const EncodedPlane& plane) {
  return packed_bytes(plane.n(), index_bits(plane.clusters()));
}

std::size_t coefficient_count_bytes(const EncodedPlane& plane, std::uint32_t max_count) {
  // A count in [0, max_count] per HRDF; prefix offsets are rebuilt at load time.
  return packed_bytes(plane.n(), index_bits(static_cast<std::uint64_t>(max_count) + 1));
}

} // namespace slf::cook
