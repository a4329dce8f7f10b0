// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/encode/codec_registry.h"

#include <array>
#include <stdexcept>

#include <fmt/format.h>

#include "slf/cook/encode/codecs/ceob.h"
#include "slf/cook/encode/codecs/cpca.h"
#include "slf/cook/encode/codecs/ksvd.h"
#include "slf/cook/encode/codecs/sh.h"

namespace slf::cook {
namespace {

// One row per method, in Method order; codec_contract_test checks the order and that every
// Method has a row, then runs the same contract checks on each.
const std::array<const Codec*, kMethodCount>& table() {
  static const std::array<const Codec*, kMethodCount> codecs{
      &ceob_codec(),
      &cpca_codec(),
      &sh_codec(),
      &ksvd_codec(),
  };
  return codecs;
}

} // namespace

std::span<const Codec* const> all_codecs() { return table(); }

const Codec& codec_for(Method method) { return *table()[static_cast<std::size_t>(method)]; }

const Codec* find_codec(std::string_view name) {
  for (const Codec* c : table())
    if (c->name() == name) return c;
  return nullptr;
}

std::vector<Method> all_methods() {
  std::vector<Method> out;
  for (const Codec* c : table()) out.push_back(c->method());
  return out;
}

const Codec& codec_named(std::string_view name) {
  if (const Codec* c = find_codec(name)) return *c;
  throw std::invalid_argument(fmt::format("unknown method '{}' ({})", name, method_names()));
}

} // namespace slf::cook
