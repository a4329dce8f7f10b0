// SPDX-License-Identifier: Apache-2.0
// The explicit table of codecs (no static self-registration: linkers drop it from static
// libraries). Adding a method is one file pair under codecs/ and one row in the table.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "slf/cook/encode/codec.h"

namespace slf::cook {

// Every codec, in Method order. Lives for the program's lifetime.
std::span<const Codec* const> all_codecs();
const Codec& codec_for(Method method);
// The codec named `name` ("ceob", "cpca", "sh", "ksvd"), or nullptr.
const Codec* find_codec(std::string_view name);
// Every method that has a codec, in Method order.
std::vector<Method> all_methods();
// The codec named `name`, or std::invalid_argument "unknown method 'x' (ceob, cpca, sh, ksvd)".
const Codec& codec_named(std::string_view name);

} // namespace slf::cook
