// SPDX-License-Identifier: Apache-2.0
// Loads a cooked glTF the way slf-view does (no GL context needed for this part) and lists the
// cooker's codecs: links slfkit::view and slfkit::cooker with all their dependencies.
#include <cstdio>

#include "slf/cook/encode/codec_registry.h"
#include "slf/view/cooked_scene.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: load_cooked <scene.gltf>\n");
    return 2;
  }
  auto scene = slf::view::load_cooked_scene(argv[1]);
  if (!scene) {
    std::fprintf(stderr, "load_cooked: %s\n", scene.error().c_str());
    return 1;
  }
  std::size_t bound = 0;
  for (const auto& mesh : scene.value().bindings)
    for (const auto& primitive : mesh) bound += primitive.object >= 0 ? 1u : 0u;
  std::printf("%s: %s, %zu primitives bound to asset objects\n", argv[1], scene.value().slf.string().c_str(), bound);
  std::printf("codecs:");
  for (const slf::Method m : slf::cook::all_methods()) std::printf(" %.*s", static_cast<int>(slf::method_traits(m).name.size()),
                                                                     slf::method_traits(m).name.data());
  std::printf("\n");
  return bound > 0 ? 0 : 1;
}
