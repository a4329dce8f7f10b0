// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/cook/cooked_gltf.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "../import/safe_files.h"
#include "slf/core/version.h"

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

json& child_array(json& parent, const char* key) {
  if (!parent.contains(key) || !parent[key].is_array()) parent[key] = json::array();
  return parent[key];
}

bool has_attribute(const json& prim, const char* semantic) {
  if (prim.contains("attributes") && prim["attributes"].is_object() && prim["attributes"].contains(semantic)) return true;
  const json* draco = nullptr;
  if (prim.contains("extensions") && prim["extensions"].is_object() && prim["extensions"].contains("KHR_draco_mesh_compression"))
    draco = &prim["extensions"]["KHR_draco_mesh_compression"];
  return draco && draco->is_object() && draco->contains("attributes") && (*draco)["attributes"].is_object() &&
         (*draco)["attributes"].contains(semantic);
}

// A file name beside the output that no URI of the input uses.
std::string unused_name(const json& doc, const std::string& stem, const std::string& suffix) {
  std::vector<std::string> taken;
  for (const char* array : {"buffers", "images"})
    if (doc.contains(array) && doc[array].is_array())
      for (const json& item : doc[array])
        if (item.is_object() && item.contains("uri") && item["uri"].is_string()) taken.push_back(item["uri"].get<std::string>());
  std::string name = stem + suffix;
  for (int n = 2; std::find(taken.begin(), taken.end(), name) != taken.end(); ++n) name = fmt::format("{}.{}{}", stem, n, suffix);
  return name;
}

// The bake's tangents as TANGENT attributes of the primitives that had none (docs/cook.md,
// "Tangents"): the bake decoded every direction in the frame of these tangents, and a runtime
// that derives its own (MikkTSpace, frame_from_normal) would decode in a rotated frame. Returns
// the bytes of the new buffer data (a whole number of 4-byte floats) and adds the buffer views
// and accessors to `doc`, pointing at buffer `buffer` from byte `base` on.
std::vector<unsigned char> add_generated_tangents(json& doc, const Scene& scene, const std::vector<bool>& cooked,
                                                  std::size_t buffer, std::size_t base) {
  static_assert(std::endian::native == std::endian::little, "glTF buffers are little-endian");
  std::vector<unsigned char> data;
  std::vector<std::pair<int, int>> done;
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    if (m >= cooked.size() || !cooked[m]) continue;
    for (const Primitive& p : scene.meshes[m].primitives) {
      if (p.generated_tangents.empty() || p.gltf_mesh < 0 || p.gltf_primitive < 0) continue;
      const std::pair<int, int> key{p.gltf_mesh, p.gltf_primitive};
      if (std::find(done.begin(), done.end(), key) != done.end()) continue; // another instance of the mesh
      done.push_back(key);
      json& prim = doc.at("meshes").at(static_cast<std::size_t>(p.gltf_mesh)).at("primitives").at(
          static_cast<std::size_t>(p.gltf_primitive));
      if (has_attribute(prim, "TANGENT")) continue;
      const std::size_t offset = data.size();
      const std::size_t bytes = p.generated_tangents.size() * sizeof(glm::vec4);
      data.resize(offset + bytes);
      std::memcpy(data.data() + offset, p.generated_tangents.data(), bytes);
      json& views = child_array(doc, "bufferViews");
      views.push_back({{"buffer", buffer}, {"byteOffset", base + offset}, {"byteLength", bytes}, {"target", 34962},
                       {"name", "SLFKIT tangents"}});
      json& accessors = child_array(doc, "accessors");
      accessors.push_back({{"bufferView", views.size() - 1},
                           {"componentType", 5126},
                           {"count", p.generated_tangents.size()},
                           {"type", "VEC4"},
                           {"extras", {{"slfkit", "the tangents the bake used, generated by slf-cook"}}}});
      child_object(prim, "attributes")["TANGENT"] = accessors.size() - 1;
    }
  }
  return data;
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
      ext["generator"] = std::string(kGenerator);
      if (!ext.contains("instances") || !ext["instances"].is_array()) ext["instances"] = json::array();
      ext["instances"].push_back({{"node", p.gltf_node}, {"object", input.asset_object[m]}, {"part", part}});
    }
  }
  json& used = doc["extensionsUsed"];
  if (!used.is_array()) used = json::array();
  if (std::find(used.begin(), used.end(), kSlfGltfExtension) == used.end()) used.push_back(kSlfGltfExtension);

  // Generated tangents go into the GLB's own binary chunk (buffer 0 without a URI, made when
  // the file has no buffer at all), else into a new buffer file beside the output.
  json& buffers = child_array(doc, "buffers");
  const bool in_chunk = binary && (buffers.empty() || (buffers[0].is_object() && !buffers[0].contains("uri")));
  std::vector<unsigned char> bin(chunks.bin.begin(), chunks.bin.end()); // 4-byte aligned (parse_glb checked)
  const std::vector<unsigned char> tangents =
      add_generated_tangents(doc, scene, input.cooked, in_chunk ? 0 : buffers.size(), in_chunk ? bin.size() : 0);
  std::string tangent_file;
  if (!tangents.empty() && in_chunk) {
    bin.insert(bin.end(), tangents.begin(), tangents.end());
    if (buffers.empty()) buffers.push_back(json::object());
    buffers[0]["byteLength"] = bin.size();
  } else if (!tangents.empty()) {
    tangent_file = unused_name(doc, stem, ".tangents.bin");
    buffers.push_back({{"uri", tangent_file}, {"byteLength", tangents.size()}, {"name", "SLFKIT tangents"}});
  }
  if (buffers.empty()) doc.erase("buffers");

  std::vector<StagedFile> staged;
  const std::string out_text = doc.dump(2) + (binary ? "" : "\n");
  if (binary) {
    const std::vector<unsigned char> glb = import::make_glb(out_text, bin);
    staged.emplace_back(target, as_bytes(glb));
  } else {
    staged.emplace_back(target, std::as_bytes(std::span(out_text)));
  }
  if (!tangent_file.empty()) staged.emplace_back(target.parent_path() / tangent_file, as_bytes(tangents));

  // External buffers and images keep their relative URIs, so they are copied beside the output.
  std::vector<fs::path> copied;
  for (const char* array : {"buffers", "images"}) {
    if (!doc.contains(array) || !doc[array].is_array()) continue;
    for (const json& item : doc[array]) {
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
      const std::string uri = item["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0 || uri == tangent_file) continue;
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
