// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/encode/codec.h"

#include "slf/format/slf_format.h"

namespace slf::cook {

std::size_t Codec::byte_cost(const EncodedPlane& plane) const {
  return static_cast<std::size_t>(format::stored_bytes(plane));
}

} // namespace slf::cook
