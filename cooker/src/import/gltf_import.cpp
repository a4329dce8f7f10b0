// SPDX-License-Identifier: Apache-2.0
// glTF 2.0 import into a world-space Scene (gltf_import.h): images, materials, lights and
// cameras, then the node hierarchy, decoding each mesh primitive once and placing it per
// node instance.
//
// based on: the glTF 2.0 specification (3.5 node transforms: local = T * R * S or matrix,
// world = parent * local; 3.7 meshes; 3.9 materials; 3.10 cameras); the extension
// specifications KHR_lights_punctual, KHR_materials_emissive_strength, KHR_materials_ior,
// KHR_materials_specular, KHR_draco_mesh_compression, KHR_mesh_quantization.
#include "importer.h"

namespace slf::cook {
namespace import {

Importer::Importer(const fs::path& path, const ImportOptions& options)
    : path_(path), options_(options), budget_(options.max_file_bytes, options.max_total_bytes) {}

Scene Importer::run() {
  std::error_code ec;
  const fs::path file = fs::canonical(path_, ec);
  if (ec) fail(fmt::format("cannot open: {}", ec.message()));
  if (!fs::is_regular_file(file)) fail("not a regular file");
  const std::vector<unsigned char> bytes = budget_.read(file);
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  model_ = load_document(bytes, ext == ".glb", file.parent_path(), options_, budget_, scene_.warnings);
  scene_.source = path_;

  for (std::size_t i = 0; i < model_.images.size(); ++i)
    in_context(image_name(i), [&] { load_image(i); });
  for (std::size_t i = 0; i < model_.materials.size(); ++i)
    scene_.materials.push_back(in_context(named("material", i, model_.materials[i].name), [&] { return material(i); }));
  traverse();
  finish_lights();
  scene_.stats.meshes = scene_.meshes.size();
  scene_.files = budget_.files();
  return std::move(scene_);
}

std::string Importer::image_name(std::size_t i) const {
  const tinygltf::Image& im = model_.images[i];
  return im.name.empty() ? (im.uri.empty() || im.uri.rfind("data:", 0) == 0 ? fmt::format("image {}", i)
                                                                               : fmt::format("image {} '{}'", i, im.uri))
                         : fmt::format("image {} '{}'", i, im.name);
}

} // namespace import

Scene import_gltf(const std::filesystem::path& path, const ImportOptions& options) {
  try {
    return import::Importer(path, options).run();
  } catch (const std::bad_alloc&) {
    throw ImportError(fmt::format("{}: out of memory", path.filename().string()));
  } catch (const std::exception& e) {
    throw ImportError(fmt::format("{}: {}", path.filename().string(), e.what()));
  }
}

} // namespace slf::cook
