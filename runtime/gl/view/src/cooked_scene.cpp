// SPDX-License-Identifier: Apache-2.0
#include "slf/view/cooked_scene.h"

#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "slf/cook/import/gltf_import.h"

namespace slf::view {
namespace {

using nlohmann::json;
constexpr const char* kExtension = "SLFKIT_surface_light_field";

// The JSON of a .gltf, or the JSON chunk of a .glb (glTF 2.0, 4.4: header, then chunk 0).
std::optional<std::string> read_json(const std::filesystem::path& path, std::string& why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    why = "cannot open";
    return std::nullopt;
  }
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() >= 12 && bytes.compare(0, 4, "glTF") == 0) {
    if (bytes.size() < 20) {
      why = "truncated GLB header";
      return std::nullopt;
    }
    std::uint32_t length = 0, type = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    std::memcpy(&type, bytes.data() + 16, 4);
    if (type != 0x4E4F534Au || 20ull + length > bytes.size()) {
      why = "GLB without a JSON chunk";
      return std::nullopt;
    }
    return bytes.substr(20, length);
  }
  return bytes;
}

} // namespace

std::filesystem::path CookedScene::slf_of(Method m) const {
  // <stem>.<method>.slf beside the referenced asset, or the asset itself for its own method.
  if (m == method) return slf;
  std::string name = slf.filename().string();
  const std::string own = fmt::format(".{}.slf", method_name(method));
  if (name.size() > own.size() && name.compare(name.size() - own.size(), own.size(), own) == 0)
    name = name.substr(0, name.size() - own.size()) + fmt::format(".{}.slf", method_name(m));
  else
    name = slf.stem().string() + fmt::format(".{}.slf", method_name(m));
  return slf.parent_path() / name;
}

gl::GlResult<CookedScene> load_cooked_scene(const std::filesystem::path& gltf, std::optional<Method> method) {
  using R = gl::GlResult<CookedScene>;
  const std::string file = gltf.string();
  std::string why;
  const auto text = read_json(gltf, why);
  if (!text) return R::failure(fmt::format("{}: {}", file, why));
  json doc;
  try {
    doc = json::parse(*text);
  } catch (const std::exception& e) {
    return R::failure(fmt::format("{}: not JSON: {}", file, e.what()));
  }
  CookedScene out;
  out.gltf = gltf;
  try {
    out.scene = cook::import_gltf(gltf);
  } catch (const cook::ImportError& e) {
    return R::failure(e.what());
  }
  // The extension on each cooked primitive: uri, method, lodLevels and the node instances.
  bool found = false;
  std::string uri, method_text;
  std::map<std::pair<int, int>, std::vector<std::pair<int, std::pair<int, int>>>> instances; // (mesh, prim) -> (node, (object, part))
  const json& meshes = doc.contains("meshes") ? doc["meshes"] : json::array();
  for (std::size_t mi = 0; mi < meshes.size(); ++mi) {
    const json& prims = meshes[mi].value("primitives", json::array());
    for (std::size_t pi = 0; pi < prims.size(); ++pi) {
      if (!prims[pi].contains("extensions") || !prims[pi]["extensions"].contains(kExtension)) continue;
      const json& ext = prims[pi]["extensions"][kExtension];
      try {
        uri = ext.at("uri").get<std::string>();
        method_text = ext.at("method").get<std::string>();
        out.lod_levels = ext.value("lodLevels", 1);
        for (const json& inst : ext.at("instances"))
          instances[{static_cast<int>(mi), static_cast<int>(pi)}].push_back(
              {inst.at("node").get<int>(), {inst.at("object").get<int>(), inst.value("part", 0)}});
      } catch (const std::exception& e) {
        return R::failure(fmt::format("{}: mesh {} primitive {}: malformed {}: {}", file, mi, pi, kExtension, e.what()));
      }
      found = true;
    }
  }
  if (!found) return R::failure(fmt::format("{}: no primitive has {}: not a cooked scene (slf-cook writes one)", file, kExtension));
  const MethodTraits* traits = find_method(method_text);
  if (traits == nullptr) return R::failure(fmt::format("{}: {} names method '{}' ({})", file, kExtension, method_text, method_names()));
  out.method = traits->method;
  out.slf = gltf.parent_path() / uri;
  if (method) {
    const std::filesystem::path other = out.slf_of(*method);
    if (!std::filesystem::exists(other))
      return R::failure(fmt::format("{}: no {} asset beside it ({} does not exist)", file, method_name(*method), other.string()));
    out.slf = other;
    out.method = *method;
  }
  for (const MethodTraits& t : method_table())
    if (std::filesystem::exists(out.slf_of(t.method))) out.methods.push_back(t.method);

  out.bindings.resize(out.scene.meshes.size());
  for (std::size_t m = 0; m < out.scene.meshes.size(); ++m) {
    const auto& prims = out.scene.meshes[m].primitives;
    out.bindings[m].resize(prims.size());
    for (std::size_t p = 0; p < prims.size(); ++p) {
      const auto it = instances.find({prims[p].gltf_mesh, prims[p].gltf_primitive});
      if (it == instances.end()) continue;
      for (const auto& [node, where] : it->second)
        if (node == prims[p].gltf_node) out.bindings[m][p] = {where.first, where.second, 0};
    }
    // Vertex placement numbers an object's vertices primitive by primitive, in part order.
    std::uint64_t offset = 0;
    for (std::size_t p = 0; p < prims.size(); ++p) {
      out.bindings[m][p].vertex_offset = offset;
      offset += prims[p].positions.size();
    }
  }
  return out;
}

} // namespace slf::view
