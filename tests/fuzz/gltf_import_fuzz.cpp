// SPDX-License-Identifier: Apache-2.0
// libFuzzer target for the glTF import path (docs/import.md): any bytes, as a .gltf or .glb
// (the importer tells them apart by their first bytes), give a Scene or an ImportError, never
// a crash, a sanitizer report, another exception, or an allocation over the caps. The
// scene's folder holds one small buffer `data.bin` and a symlink `outside.bin` that points out
// of it, so mutated URIs reach real file reads and the confinement check; tinygltf, Draco and
// stb_image (through data URIs and GLB chunks) all see mutated bytes. Caps are lowered so that
// a hostile count is refused, not allocated.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "slf/cook/import/gltf_import.h"

namespace {

namespace fs = std::filesystem;

const fs::path& scene_folder() {
  static const fs::path dir = [] {
    std::string pattern = (fs::temp_directory_path() / "slf-gltf-fuzz-XXXXXX").string();
    if (!mkdtemp(pattern.data())) std::abort();
    const fs::path d = pattern;
    std::ofstream bin(d / "data.bin", std::ios::binary);
    for (int i = 0; i < 4096; ++i) bin.put(static_cast<char>(i * 37 + (i >> 8)));
    std::error_code ec;
    fs::create_symlink("/etc/hostname", d / "outside.bin", ec); // must be refused as outside the folder
    return d;
  }();
  return dir;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path path = scene_folder() / "scene.gltf";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  slf::cook::ImportOptions options;
  options.max_file_bytes = 8u << 20;
  options.max_total_bytes = 16u << 20;
  options.max_json_bytes = 4u << 20;
  options.max_vertices_per_primitive = 1u << 16;
  options.max_indices_per_primitive = 3u << 16;
  options.max_total_triangles = 1u << 18;
  options.max_nodes = 1u << 12;
  options.max_image_width = options.max_image_height = 1024;
  options.max_image_pixels = 1u << 18;
  options.max_total_image_pixels = 1u << 20;
  try {
    const slf::cook::Scene scene = slf::cook::import_gltf(path, options);
    (void)scene;
  } catch (const slf::cook::ImportError&) {
    // the documented failure
  }
  return 0;
}
