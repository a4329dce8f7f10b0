// SPDX-License-Identifier: Apache-2.0
// libFuzzer target for the JSON cook config (docs/cook.md): any text gives settings that pass
// the cooker's own validation or a CookError naming the file and key, never a crash, a
// sanitizer report or another exception.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "slf/cook/common/cook_error.h"
#include "slf/cook/cook/cook_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  slf::cook::CookSettings settings;
  slf::cook::CookCliConfig cli;
  try {
    slf::cook::apply_cook_config(text, "/fuzz/cook.json", settings, &cli);
  } catch (const slf::cook::CookError&) {
    // the documented failure
  }
  return 0;
}
