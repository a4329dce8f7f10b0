#include "slf/cook/cook/cooked_gltf.h"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "../import/safe_files.h"

namespace slf::cook {
namespace {

namespace fs = std::filesystem;
// ordered_json keeps the input's key order, so the output diffs cleanly against the input.
using json = nlohmann::ordered_json;

std::vector<unsigned char> read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(fmt::format("{}: cannot read", path.string()));
  return bytes;
}

std::span<const std::byte> as_bytes(std::span<const unsigned char> v) { return std::as_bytes(v); }

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

json& child_object(json& parent, const char* key) {
  if (!parent.contains(key) || !parent[key].is_object()) parent[key] = json::object();
  return parent[key];
}

} // namespace

std::vector<StagedFile> stage_cooked_gltf(const CookedGltfInput& input, const fs::path& out_folder,
                                          const std::string& stem) {
  const Scene& scene = *input.scene;
  const fs::path source = scene.files.empty() ? fs::canonical(scene.source) : scene.files.front();
  const fs::path folder = source.parent_path();

  // The importer accepted this file moments ago, so it parses; re-read it rather than keep
  // every input's bytes alive through the bake.
  const std::vector<unsigned char> bytes = read_all(source);
  const bool binary = import::is_glb(bytes);
  const fs::path target = out_folder / (stem + (binary ? ".glb" : ".gltf"));
  if (same_file(source, target))
    throw std::invalid_argument(fmt::format("{}: the cooked scene would replace the input scene; choose another output folder",
                                            target.string()));
  import::GlbChunks chunks;
  std::span<const unsigned char> text = bytes;
  if (binary) {
    chunks = import::parse_glb(bytes);
    text = chunks.json;
  }
  json doc = json::parse(text.begin(), text.end());

  // One extension object per glTF primitive; a mesh instanced by several nodes is several
  // objects, each listed as an instance (node, object, part = primitive position in the object).
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    if (m >= input.cooked.size() || !input.cooked[m]) continue;
    const Mesh& mesh = scene.meshes[m];
    for (std::size_t part = 0; part < mesh.primitives.size(); ++part) {
      const Primitive& p = mesh.primitives[part];
      if (p.gltf_mesh < 0 || p.gltf_primitive < 0) continue;
      json& prim = doc.at("meshes").at(static_cast<std::size_t>(p.gltf_mesh)).at("primitives").at(
          static_cast<std::size_t>(p.gltf_primitive));
      json& ext = child_object(child_object(prim, "extensions"), kSlfGltfExtension);
      ext["uri"] = input.slf_uri;
      ext["method"] = std::string(method_name(input.method));
      ext["lodLevels"] = input.lod_levels;
      if (!ext.contains("instances") || !ext["instances"].is_array()) ext["instances"] = json::array();
      ext["instances"].push_back({{"node", p.gltf_node}, {"object", input.asset_object[m]}, {"part", part}});
    }
  }
  json& used = doc["extensionsUsed"];
  if (!used.is_array()) used = json::array();
  if (std::find(used.begin(), used.end(), kSlfGltfExtension) == used.end()) used.push_back(kSlfGltfExtension);

  std::vector<StagedFile> staged;
  const std::string out_text = doc.dump(2) + (binary ? "" : "\n");
  if (binary) {
    const std::vector<unsigned char> glb = import::make_glb(out_text, chunks.bin);
    staged.emplace_back(target, as_bytes(glb));
  } else {
    staged.emplace_back(target, std::as_bytes(std::span(out_text)));
  }

  // External buffers and images keep their relative URIs, so they are copied beside the output.
  std::vector<fs::path> copied;
  for (const char* array : {"buffers", "images"}) {
    if (!doc.contains(array) || !doc[array].is_array()) continue;
    for (const json& item : doc[array]) {
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
      const std::string uri = item["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue;
      const fs::path from = import::resolve_in_folder(folder, uri);
      const fs::path to = target.parent_path() / from.lexically_relative(folder);
      if (std::find(copied.begin(), copied.end(), to) != copied.end()) continue; // shared by several items
      copied.push_back(to);
      if (same_file(from, to))
        throw std::invalid_argument(fmt::format("{}: copying the scene's resources would replace '{}'; choose another output folder",
                                                target.string(), from.string()));
      std::error_code ec;
      fs::create_directories(to.parent_path(), ec);
      if (ec) throw std::runtime_error(fmt::format("{}: cannot create: {}", to.parent_path().string(), ec.message()));
      const std::vector<unsigned char> data = read_all(from);
      staged.emplace_back(to, as_bytes(data));
    }
  }
  return staged;
}

} // namespace slf::cook
