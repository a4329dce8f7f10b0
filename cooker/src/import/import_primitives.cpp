// SPDX-License-Identifier: Apache-2.0
// Decoding glTF mesh primitives (importer.h): accessors or Draco, every index and primitive
// type, generated normals and tangents, once per primitive however many nodes use it.
#include "importer.h"

namespace slf::cook::import {

std::string Importer::primitive_name(std::size_t mesh, std::size_t prim) const {
  return fmt::format("{} primitive {}", named("mesh", mesh, model_.meshes[mesh].name), prim);
}

// Decodes mesh `mi` primitive `pi` in local space; nullopt when it is skipped (points or
// lines). Cached: instancing a mesh on several nodes decodes it once.
const std::optional<LocalPrimitive>& Importer::local_primitive(std::size_t mi, std::size_t pi) {
  const auto key = std::make_pair(mi, pi);
  const auto it = local_cache_.find(key);
  if (it != local_cache_.end()) return it->second;
  auto decoded = in_context(primitive_name(mi, pi), [&] { return decode_primitive(mi, pi); });
  return local_cache_.emplace(key, std::move(decoded)).first->second;
}

std::optional<LocalPrimitive> Importer::decode_primitive(std::size_t mi, std::size_t pi) {
  const tinygltf::Primitive& p = model_.meshes[mi].primitives[pi];
  if (p.mode >= 0 && p.mode <= 3) {
    static constexpr const char* kModes[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
    scene_.warnings.push_back({ImportWarningCode::skipped_non_triangles,
                               fmt::format("{}: mode {} ({}) is not triangles: skipped", primitive_name(mi, pi), p.mode,
                                           kModes[p.mode])});
    ++scene_.stats.skipped_primitives;
    return std::nullopt;
  }
  if (p.mode < 4 || p.mode > 6) fail(fmt::format("mode {} is not a glTF primitive mode", p.mode));
  if (!p.targets.empty() && !warned_morph_) {
    warned_morph_ = true;
    scene_.warnings.push_back({ImportWarningCode::unused_feature,
                               fmt::format("{}: morph targets are ignored (the base mesh is imported)", primitive_name(mi, pi))});
  }

  std::optional<import::DracoPrimitive> draco;
  if (const auto ext = p.extensions.find("KHR_draco_mesh_compression"); ext != p.extensions.end()) {
    draco = import::decode_draco(model_, p, ext->second, options_.max_vertices_per_primitive,
                                 options_.max_indices_per_primitive);
    ++scene_.stats.draco_primitives;
  }

  // One attribute as floats, from Draco when the extension carries it, else its accessor.
  const auto attribute = [&](const std::string& semantic, std::span<const int> components)
      -> std::optional<import::FloatAccessor> {
    if (draco) {
      const auto d = draco->attributes.find(semantic);
      if (d != draco->attributes.end()) {
        if (std::find(components.begin(), components.end(), d->second.components) == components.end())
          fail(fmt::format("attribute {}: {} components not allowed", semantic, d->second.components));
        return import::FloatAccessor{draco->num_points, d->second.components, d->second.values};
      }
    }
    const auto a = p.attributes.find(semantic);
    if (a == p.attributes.end()) return std::nullopt;
    return in_context(fmt::format("attribute {}", semantic), [&] {
      return import::read_floats(model_, a->second, components, options_.max_vertices_per_primitive);
    });
  };
  static constexpr int k2[] = {2}, k3[] = {3}, k4[] = {4}, k34[] = {3, 4};
  const auto position = attribute("POSITION", k3);
  if (!position) fail("no POSITION attribute");
  const std::size_t nv = position->count;
  const auto same_count = [&](const std::optional<import::FloatAccessor>& a, const char* semantic) {
    if (a && a->count != nv) fail(fmt::format("attribute {} has {} elements but POSITION has {}", semantic, a->count, nv));
  };

  LocalPrimitive local;
  local.positions.resize(nv);
  for (std::size_t i = 0; i < nv; ++i)
    local.positions[i] = {position->values[i * 3], position->values[i * 3 + 1], position->values[i * 3 + 2]};
  if (const auto n = attribute("NORMAL", k3)) {
    same_count(n, "NORMAL");
    local.normals.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) local.normals[i] = {n->values[i * 3], n->values[i * 3 + 1], n->values[i * 3 + 2]};
  }
  if (const auto t = attribute("TANGENT", k4)) {
    same_count(t, "TANGENT");
    local.tangents.resize(nv);
    for (std::size_t i = 0; i < nv; ++i)
      local.tangents[i] = {t->values[i * 4], t->values[i * 4 + 1], t->values[i * 4 + 2], t->values[i * 4 + 3]};
  }
  for (int set = 0; set < 2; ++set) {
    const std::string semantic = fmt::format("TEXCOORD_{}", set);
    if (const auto uv = attribute(semantic, k2)) {
      same_count(uv, semantic.c_str());
      auto& dst = set == 0 ? local.texcoord0 : local.texcoord1;
      dst.resize(nv);
      for (std::size_t i = 0; i < nv; ++i) dst[i] = {uv->values[i * 2], uv->values[i * 2 + 1]};
    }
  }
  if (const auto c = attribute("COLOR_0", k34)) {
    same_count(c, "COLOR_0");
    local.colors.resize(nv);
    const auto k = static_cast<std::size_t>(c->components);
    for (std::size_t i = 0; i < nv; ++i)
      local.colors[i] = {c->values[i * k], c->values[i * k + 1], c->values[i * k + 2], k == 4 ? c->values[i * k + 3] : 1.0f};
  }

  std::vector<std::uint32_t> indices;
  if (draco) {
    indices = draco->indices;
  } else if (p.indices >= 0) {
    indices = in_context("indices", [&] {
      return import::read_indices(model_, p.indices, options_.max_indices_per_primitive);
    });
  } else {
    if (nv > options_.max_indices_per_primitive)
      fail(fmt::format("{} vertices without indices exceed the cap of {} indices", nv, options_.max_indices_per_primitive));
    indices.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) indices[i] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= nv)
      fail(fmt::format("{}index {} = {} is not below the vertex count {}", p.indices >= 0 ? fmt::format("accessor {}: ", p.indices) : "",
                       i, indices[i], nv));
  std::size_t leftover = 0;
  local.triangles = import::triangulate(p.mode, indices, leftover);
  if (leftover != 0)
    scene_.warnings.push_back({ImportWarningCode::incomplete_triangles,
                               fmt::format("{}: {} trailing indices form no whole triangle: ignored", primitive_name(mi, pi), leftover)});

  // Tangents follow the normal map's UV set (MikkTSpace is defined per UV set).
  if (p.material >= 0 && static_cast<std::size_t>(p.material) < model_.materials.size()) {
    const auto& nt = model_.materials[static_cast<std::size_t>(p.material)].normalTexture;
    if (nt.index >= 0 && nt.texCoord == 1) local.tangent_texcoord = 1;
  }
  import::generate_local_tangents(local);
  return local;
}

} // namespace slf::cook::import
