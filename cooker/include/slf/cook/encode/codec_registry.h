// The explicit table of codecs (no static self-registration: linkers drop it from static
// libraries). Adding a method is one file pair under codecs/ and one row in the table.
#pragma once

#include <span>
#include <string_view>

#include "slf/cook/encode/codec.h"

namespace slf::cook {

// Every codec, in Method order. Lives for the program's lifetime.
std::span<const Codec* const> all_codecs();
const Codec& codec_for(Method method);
// The codec named `name` ("ceob", "cpca", "sh", "ksvd"), or nullptr.
const Codec* find_codec(std::string_view name);

} // namespace slf::cook
