// glTF 2.0 import into a world-space Scene (gltf_import.h): images, materials, lights and
// cameras, then the node hierarchy, decoding each mesh primitive once and placing it per
// node instance.
//
// based on: the glTF 2.0 specification (3.5 node transforms: local = T * R * S or matrix,
// world = parent * local; 3.7 meshes; 3.9 materials; 3.10 cameras); the extension
// specifications KHR_lights_punctual, KHR_materials_emissive_strength, KHR_materials_ior,
// KHR_materials_specular, KHR_draco_mesh_compression, KHR_mesh_quantization.
#include "slf/cook/import/gltf_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>

#include "accessor_read.h"
#include "draco_decode.h"
#include "gltf_document.h"
#include "image_decode.h"
#include "mesh_build.h"
#include "safe_files.h"
#include "slf/cook/import/metal_ior.h"

namespace slf::cook {
namespace {

namespace fs = std::filesystem;
using import::LocalPrimitive;

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

// Runs `body`, prefixing any std::runtime_error it throws with `where`.
template <class F> auto in_context(const std::string& where, F&& body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", where, e.what()));
  }
}

std::string named(const char* kind, std::size_t index, const std::string& name) {
  return name.empty() ? fmt::format("{} {}", kind, index) : fmt::format("{} '{}'", kind, name);
}

double finite_number(const tinygltf::Value& v, const char* key) {
  if (!v.IsNumber()) fail(fmt::format("'{}' is not a number", key));
  const double d = v.GetNumberAsDouble();
  if (!std::isfinite(d)) fail(fmt::format("'{}' is not finite", key));
  return d;
}

float in_range(double v, double lo, double hi, const char* what) {
  if (!std::isfinite(v) || v < lo || v > hi) fail(fmt::format("{} = {} is not in [{}, {}]", what, v, lo, hi));
  return static_cast<float>(v);
}

glm::vec3 vec3_of(const std::vector<double>& v, glm::vec3 fallback, double lo, double hi, const char* what) {
  if (v.empty()) return fallback;
  if (v.size() != 3) fail(fmt::format("{} has {} components, not 3", what, v.size()));
  return {in_range(v[0], lo, hi, what), in_range(v[1], lo, hi, what), in_range(v[2], lo, hi, what)};
}

glm::vec3 vec3_of(const tinygltf::Value& v, double lo, double hi, const char* what) {
  if (!v.IsArray() || v.ArrayLen() != 3) fail(fmt::format("{} is not an array of 3 numbers", what));
  glm::vec3 out;
  for (int c = 0; c < 3; ++c) out[c] = in_range(finite_number(v.Get(c), what), lo, hi, what);
  return out;
}

class Importer {
public:
  Importer(const fs::path& path, const ImportOptions& options)
      : path_(path), options_(options), budget_(options.max_file_bytes, options.max_total_bytes) {}

  Scene run() {
    std::error_code ec;
    const fs::path file = fs::canonical(path_, ec);
    if (ec) fail(fmt::format("cannot open: {}", ec.message()));
    if (!fs::is_regular_file(file)) fail("not a regular file");
    const std::vector<unsigned char> bytes = budget_.read(file);
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    model_ = import::load_document(bytes, ext == ".glb", file.parent_path(), options_, budget_, scene_.warnings);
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

private:
  std::string image_name(std::size_t i) const {
    const tinygltf::Image& im = model_.images[i];
    return im.name.empty() ? (im.uri.empty() || im.uri.rfind("data:", 0) == 0 ? fmt::format("image {}", i)
                                                                                 : fmt::format("image {} '{}'", i, im.uri))
                           : fmt::format("image {} '{}'", i, im.name);
  }

  // ---- images and textures ------------------------------------------------------------------

  void load_image(std::size_t i) {
    const tinygltf::Image& im = model_.images[i];
    std::span<const unsigned char> bytes;
    if (im.bufferView >= 0)
      bytes = import::buffer_view_bytes(model_, im.bufferView);
    else if (im.as_is)
      bytes = im.image;
    else
      fail("no image data (neither a readable URI nor a bufferView)");
    Image out;
    out.name = im.name.empty() ? (im.uri.rfind("data:", 0) == 0 ? fmt::format("image {}", i) : im.uri) : im.name;
    const import::ImageLimits limits{options_.max_image_width, options_.max_image_height, options_.max_image_pixels};
    import::decode_texture(bytes, limits, out);
    image_pixels_ += static_cast<std::uint64_t>(out.width) * static_cast<std::uint64_t>(out.height);
    if (image_pixels_ > options_.max_total_image_pixels)
      fail(fmt::format("the images so far hold {} pixels, over the cap max_total_image_pixels = {}", image_pixels_,
                       options_.max_total_image_pixels));
    scene_.images.push_back(std::move(out));
  }

  static Wrap wrap_of(int mode) {
    switch (mode) {
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Wrap::clamp_to_edge;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Wrap::mirrored_repeat;
    case TINYGLTF_TEXTURE_WRAP_REPEAT: return Wrap::repeat;
    default: fail(fmt::format("sampler wrap mode {} is not a glTF wrap mode", mode));
    }
  }

  TextureRef texture(int index, int texcoord, bool srgb, const char* slot) {
    TextureRef ref;
    if (index < 0) return ref;
    return in_context(slot, [&] {
      if (static_cast<std::size_t>(index) >= model_.textures.size())
        fail(fmt::format("texture {} out of range ({} textures)", index, model_.textures.size()));
      const tinygltf::Texture& tex = model_.textures[static_cast<std::size_t>(index)];
      if (tex.source < 0 || static_cast<std::size_t>(tex.source) >= model_.images.size())
        fail(fmt::format("texture {}: source {} is not an image ({} images)", index, tex.source, model_.images.size()));
      if (texcoord < 0 || texcoord > 1) {
        scene_.warnings.push_back({ImportWarningCode::unused_feature,
                                   fmt::format("{}: texture {} uses TEXCOORD_{}; only sets 0 and 1 are imported, so it is ignored",
                                               slot, index, texcoord)});
        return TextureRef{};
      }
      ref.image = tex.source;
      ref.texcoord = texcoord;
      ref.srgb = srgb;
      if (tex.sampler >= 0) {
        if (static_cast<std::size_t>(tex.sampler) >= model_.samplers.size())
          fail(fmt::format("texture {}: sampler {} out of range ({} samplers)", index, tex.sampler, model_.samplers.size()));
        const tinygltf::Sampler& s = model_.samplers[static_cast<std::size_t>(tex.sampler)];
        ref.wrap_s = wrap_of(s.wrapS);
        ref.wrap_t = wrap_of(s.wrapT);
        ref.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
      }
      return ref;
    });
  }

  TextureRef texture_from_value(const tinygltf::Value& info, bool srgb, const char* slot) {
    if (!info.IsObject()) fail(fmt::format("{} is not an object", slot));
    const tinygltf::Value& index = info.Get("index");
    if (!index.IsInt()) fail(fmt::format("{}: no integer 'index'", slot));
    const tinygltf::Value& tc = info.Get("texCoord");
    const int texcoord = tc.IsInt() ? tc.GetNumberAsInt() : 0;
    return texture(index.GetNumberAsInt(), texcoord, srgb, slot);
  }

  // ---- materials ----------------------------------------------------------------------------

  Material material(std::size_t i) {
    const tinygltf::Material& m = model_.materials[i];
    Material out;
    out.name = m.name.empty() ? fmt::format("material {}", i) : m.name;
    const auto& pbr = m.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4)
      fail(fmt::format("baseColorFactor has {} components, not 4", pbr.baseColorFactor.size()));
    for (int c = 0; c < 4; ++c)
      out.base_color_factor[c] = in_range(pbr.baseColorFactor[static_cast<std::size_t>(c)], 0.0, 1.0, "baseColorFactor");
    out.metallic_factor = in_range(pbr.metallicFactor, 0.0, 1.0, "metallicFactor");
    out.roughness_factor = in_range(pbr.roughnessFactor, 0.0, 1.0, "roughnessFactor");
    out.base_color_texture = texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, true, "baseColorTexture");
    out.metallic_roughness_texture = texture(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord, false,
                                             "metallicRoughnessTexture");
    out.normal_texture = texture(m.normalTexture.index, m.normalTexture.texCoord, false, "normalTexture");
    if (!std::isfinite(m.normalTexture.scale)) fail("normalTexture.scale is not finite");
    out.normal_scale = static_cast<float>(m.normalTexture.scale);
    out.emissive_factor = vec3_of(m.emissiveFactor, glm::vec3(0.0f), 0.0, 1.0, "emissiveFactor");
    out.emissive_texture = texture(m.emissiveTexture.index, m.emissiveTexture.texCoord, true, "emissiveTexture");
    out.double_sided = m.doubleSided;
    if (m.alphaMode == "OPAQUE") out.alpha_mode = AlphaMode::opaque;
    else if (m.alphaMode == "MASK") out.alpha_mode = AlphaMode::mask;
    else if (m.alphaMode == "BLEND") out.alpha_mode = AlphaMode::blend;
    else fail(fmt::format("alphaMode '{}' is not OPAQUE, MASK or BLEND", m.alphaMode));
    out.alpha_cutoff = in_range(m.alphaCutoff, 0.0, 1e30, "alphaCutoff");

    for (const auto& [name, ext] : m.extensions) {
      in_context(name, [&] {
        if (!ext.IsObject()) fail("the extension is not an object");
        if (name == "KHR_materials_emissive_strength") {
          if (ext.Has("emissiveStrength"))
            out.emissive_strength = in_range(finite_number(ext.Get("emissiveStrength"), "emissiveStrength"), 0.0, 1e30,
                                             "emissiveStrength");
        } else if (name == "KHR_materials_ior") {
          if (ext.Has("ior")) {
            const double ior = finite_number(ext.Get("ior"), "ior");
            if (!(ior == 0.0 || ior >= 1.0)) fail(fmt::format("ior = {} is neither 0 nor >= 1", ior));
            out.ior = static_cast<float>(ior);
          }
        } else if (name == "KHR_materials_specular") {
          if (ext.Has("specularFactor"))
            out.specular_factor = in_range(finite_number(ext.Get("specularFactor"), "specularFactor"), 0.0, 1.0, "specularFactor");
          if (ext.Has("specularColorFactor"))
            out.specular_color_factor = vec3_of(ext.Get("specularColorFactor"), 0.0, 1e30, "specularColorFactor");
          if (ext.Has("specularTexture")) out.specular_texture = texture_from_value(ext.Get("specularTexture"), false, "specularTexture");
          if (ext.Has("specularColorTexture"))
            out.specular_color_texture = texture_from_value(ext.Get("specularColorTexture"), true, "specularColorTexture");
        }
        // Other material extensions are reported once from extensionsUsed.
      });
    }
    in_context("extras", [&] { material_extras(m.extras, out); });
    return out;
  }

  // slfkit's own keys in a material's extras (docs/import.md). Keys that start with "slf_"
  // but are not known are errors: a typo must not silently give a plain material.
  static void material_extras(const tinygltf::Value& extras, Material& out) {
    if (!extras.IsObject()) return;
    for (const std::string& key : extras.Keys()) {
      if (key.rfind("slf_", 0) != 0) continue;
      const tinygltf::Value& v = extras.Get(key);
      if (key == "slf_conductor") {
        Conductor c;
        if (v.IsString()) {
          const auto preset = find_metal_ior(v.Get<std::string>());
          if (!preset)
            fail(fmt::format("slf_conductor '{}' is not a preset (gold, silver, gold-pbrt, silver-pbrt)", v.Get<std::string>()));
          c.preset = std::string(preset->name);
          c.eta = preset->eta;
          c.k = preset->k;
        } else if (v.IsObject()) {
          for (const std::string& k : v.Keys())
            if (k != "eta" && k != "k") fail(fmt::format("slf_conductor: unknown key '{}' (known: eta, k)", k));
          c.preset = "custom";
          c.eta = vec3_of(v.Get("eta"), 1e-4, 100.0, "slf_conductor.eta");
          c.k = vec3_of(v.Get("k"), 0.0, 100.0, "slf_conductor.k");
        } else {
          fail("slf_conductor is neither a preset name nor an {\"eta\": [r,g,b], \"k\": [r,g,b]} object");
        }
        out.conductor = c;
      } else if (key == "slf_perfect_specular") {
        if (!v.IsBool()) fail("slf_perfect_specular is not true or false");
        out.perfect_specular = v.Get<bool>();
      } else {
        fail(fmt::format("unknown key '{}' (known: slf_conductor, slf_perfect_specular)", key));
      }
    }
  }

  int default_material() {
    if (default_material_ < 0) {
      Material m;
      m.name = "default";
      default_material_ = static_cast<int>(model_.materials.size());
      scene_.materials.push_back(m);
    }
    return default_material_;
  }

  // ---- primitives ---------------------------------------------------------------------------

  std::string primitive_name(std::size_t mesh, std::size_t prim) const {
    return fmt::format("{} primitive {}", named("mesh", mesh, model_.meshes[mesh].name), prim);
  }

  // Decodes mesh `mi` primitive `pi` in local space; nullopt when it is skipped (points or
  // lines). Cached: instancing a mesh on several nodes decodes it once.
  const std::optional<LocalPrimitive>& local_primitive(std::size_t mi, std::size_t pi) {
    const auto key = std::make_pair(mi, pi);
    const auto it = local_cache_.find(key);
    if (it != local_cache_.end()) return it->second;
    auto decoded = in_context(primitive_name(mi, pi), [&] { return decode_primitive(mi, pi); });
    return local_cache_.emplace(key, std::move(decoded)).first->second;
  }

  std::optional<LocalPrimitive> decode_primitive(std::size_t mi, std::size_t pi) {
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
    return local;
  }

  // ---- the node hierarchy --------------------------------------------------------------------

  static glm::dmat4 local_matrix(const tinygltf::Node& n) {
    const auto check = [](const std::vector<double>& v, std::size_t size, const char* what) {
      if (!v.empty() && v.size() != size) fail(fmt::format("{} has {} numbers, not {}", what, v.size(), size));
      for (double d : v)
        if (!std::isfinite(d)) fail(fmt::format("{} is not finite", what));
    };
    check(n.matrix, 16, "matrix");
    check(n.translation, 3, "translation");
    check(n.rotation, 4, "rotation");
    check(n.scale, 3, "scale");
    if (!n.matrix.empty()) return glm::make_mat4(n.matrix.data()); // column-major, as glTF stores it
    glm::dmat4 m(1.0);
    if (!n.translation.empty()) m[3] = glm::dvec4(n.translation[0], n.translation[1], n.translation[2], 1.0);
    if (!n.rotation.empty()) {
      glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]); // glTF stores x, y, z, w
      const double len = glm::length(q);
      if (!(len > 0.0)) fail("rotation is a zero quaternion");
      m = m * glm::dmat4(glm::mat3_cast(q / len));
    }
    if (!n.scale.empty()) m = m * glm::scale(glm::dmat4(1.0), glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
    return m;
  }

  void traverse() {
    std::vector<int> roots;
    if (!model_.scenes.empty()) {
      std::size_t s = 0;
      if (model_.defaultScene >= 0) {
        if (static_cast<std::size_t>(model_.defaultScene) >= model_.scenes.size())
          fail(fmt::format("scene {} out of range ({} scenes)", model_.defaultScene, model_.scenes.size()));
        s = static_cast<std::size_t>(model_.defaultScene);
      }
      if (model_.scenes.size() > 1)
        scene_.warnings.push_back({ImportWarningCode::unused_feature,
                                   fmt::format("the file has {} scenes; only scene {} is imported", model_.scenes.size(), s)});
      roots = model_.scenes[s].nodes;
    } else {
      // No scenes: every node that is nobody's child is a root (the spec leaves such files to
      // the application; importing everything is the least surprising choice).
      std::vector<char> child(model_.nodes.size(), 0);
      for (const auto& n : model_.nodes)
        for (int c : n.children)
          if (c >= 0 && static_cast<std::size_t>(c) < child.size()) child[static_cast<std::size_t>(c)] = 1;
      for (std::size_t i = 0; i < model_.nodes.size(); ++i)
        if (!child[i]) roots.push_back(static_cast<int>(i));
    }

    std::vector<char> visited(model_.nodes.size(), 0);
    std::vector<std::pair<int, glm::dmat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, glm::dmat4(1.0));
    std::size_t instances = 0;
    while (!stack.empty()) {
      const auto [index, parent] = stack.back();
      stack.pop_back();
      if (index < 0 || static_cast<std::size_t>(index) >= model_.nodes.size())
        fail(fmt::format("node {} out of range ({} nodes)", index, model_.nodes.size()));
      const auto ui = static_cast<std::size_t>(index);
      if (visited[ui]) fail(fmt::format("node {} is reached twice: the node hierarchy must be a forest", index));
      visited[ui] = 1;
      if (++instances > options_.max_nodes) fail(fmt::format("more than max_nodes = {} nodes", options_.max_nodes));
      const tinygltf::Node& node = model_.nodes[ui];
      const std::string where = named("node", ui, node.name);
      const glm::dmat4 world = in_context(where, [&] { return parent * local_matrix(node); });
      place(ui, world, where);
      for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, world);
    }
  }

  // Instances node `ni`'s mesh, camera and light at `world`. Mesh errors name the mesh and
  // primitive (each is decoded once, whichever node uses it); the rest names the node.
  void place(std::size_t ni, const glm::dmat4& world, const std::string& where) {
    const tinygltf::Node& node = model_.nodes[ni];
    if (node.skin >= 0 && !warned_skin_) {
      warned_skin_ = true;
      scene_.warnings.push_back({ImportWarningCode::unused_feature, "skins are ignored (meshes are imported in their bind pose)"});
    }
    if (node.mesh >= 0) place_mesh(ni, world);
    in_context(where, [&] {
      if (node.camera >= 0) place_camera(ni, world);
      if (const auto ext = node.extensions.find("KHR_lights_punctual"); ext != node.extensions.end()) {
        const tinygltf::Value& light = ext->second.Get("light");
        if (!light.IsInt()) fail("KHR_lights_punctual: no integer 'light'");
        place_light(light.GetNumberAsInt(), world);
      }
    });
  }

  void place_mesh(std::size_t ni, const glm::dmat4& world) {
    const tinygltf::Node& node = model_.nodes[ni];
    if (static_cast<std::size_t>(node.mesh) >= model_.meshes.size())
      fail(fmt::format("{}: mesh {} out of range ({} meshes)", named("node", ni, node.name), node.mesh, model_.meshes.size()));
    const auto mi = static_cast<std::size_t>(node.mesh);
    const tinygltf::Mesh& gm = model_.meshes[mi];
    Mesh mesh;
    mesh.name = !node.name.empty() ? node.name : (!gm.name.empty() ? gm.name : fmt::format("node {}", ni));
    for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
      const std::optional<LocalPrimitive>& local = local_primitive(mi, pi);
      if (!local) continue;
      const tinygltf::Primitive& gp = gm.primitives[pi];
      Primitive prim;
      prim.name = fmt::format("{} ({})", primitive_name(mi, pi), named("node", ni, node.name));
      prim.gltf_mesh = static_cast<int>(mi);
      prim.gltf_primitive = static_cast<int>(pi);
      prim.gltf_node = static_cast<int>(ni);
      if (gp.material >= 0) {
        if (static_cast<std::size_t>(gp.material) >= model_.materials.size())
          fail(fmt::format("{}: material {} out of range ({} materials)", primitive_name(mi, pi), gp.material, model_.materials.size()));
        prim.material = gp.material;
      } else {
        prim.material = default_material();
      }
      import::BuildReport report;
      import::build_primitive(*local, world, options_.missing_normals, prim, report);
      note(prim, report);
      if (prim.indices.empty()) {
        scene_.warnings.push_back({ImportWarningCode::empty_primitive, fmt::format("{}: no triangles: skipped", prim.name)});
        ++scene_.stats.skipped_primitives;
        continue;
      }
      scene_.stats.triangles += prim.triangle_count();
      if (scene_.stats.triangles > options_.max_total_triangles)
        fail(fmt::format("the scene has more than max_total_triangles = {} triangles", options_.max_total_triangles));
      scene_.stats.vertices += prim.positions.size();
      ++scene_.stats.primitives;
      mesh.primitives.push_back(std::move(prim));
    }
    if (!mesh.primitives.empty()) scene_.meshes.push_back(std::move(mesh));
  }

  void note(const Primitive& prim, const import::BuildReport& r) {
    scene_.stats.nonfinite_vertices += r.nonfinite_vertices;
    scene_.stats.dropped_nonfinite_triangles += r.dropped_triangles;
    scene_.stats.generated_normals += r.generated_normals ? 1 : 0;
    scene_.stats.generated_tangents += r.generated_tangents ? 1 : 0;
    if (r.dropped_triangles != 0)
      scene_.warnings.push_back({ImportWarningCode::dropped_non_finite,
                                 fmt::format("{}: {} vertices have NaN or Inf positions; {} triangles using them dropped", prim.name,
                                             r.nonfinite_vertices, r.dropped_triangles)});
    if (r.repaired != 0)
      scene_.warnings.push_back({ImportWarningCode::repaired_attributes,
                                 fmt::format("{}: {} non-finite or zero normals, tangents, UVs or colours replaced", prim.name,
                                             r.repaired)});
    if (r.ignored_tangents)
      scene_.warnings.push_back({ImportWarningCode::ignored_tangents,
                                 fmt::format("{}: TANGENT ignored because NORMAL is missing (glTF 2.0, 3.7.2.1); tangents regenerated",
                                             prim.name)});
  }

  void place_camera(std::size_t ni, const glm::dmat4& world) {
    const tinygltf::Node& node = model_.nodes[ni];
    if (static_cast<std::size_t>(node.camera) >= model_.cameras.size())
      fail(fmt::format("camera {} out of range ({} cameras)", node.camera, model_.cameras.size()));
    const tinygltf::Camera& c = model_.cameras[static_cast<std::size_t>(node.camera)];
    Camera out;
    out.name = !c.name.empty() ? c.name : named("node", ni, node.name);
    in_context(named("camera", static_cast<std::size_t>(node.camera), c.name), [&] {
      if (c.type == "perspective") {
        const auto& p = c.perspective;
        out.yfov = in_range(p.yfov, 1e-6, std::numbers::pi - 1e-6, "yfov");
        out.znear = in_range(p.znear, 1e-30, 1e30, "znear");
        out.zfar = p.zfar == 0.0 ? 0.0f : in_range(p.zfar, p.znear, 1e30, "zfar");
        out.aspect_ratio = p.aspectRatio == 0.0 ? 0.0f : in_range(p.aspectRatio, 1e-6, 1e6, "aspectRatio");
      } else if (c.type == "orthographic") {
        const auto& o = c.orthographic;
        out.orthographic = true;
        out.xmag = in_range(std::abs(o.xmag), 1e-30, 1e30, "xmag");
        out.ymag = in_range(std::abs(o.ymag), 1e-30, 1e30, "ymag");
        out.znear = in_range(o.znear, 0.0, 1e30, "znear");
        out.zfar = in_range(o.zfar, o.znear + 1e-30, 1e30, "zfar");
      } else {
        fail(fmt::format("type '{}' is not perspective or orthographic", c.type));
      }
      // The node's frame without scale or shear: back = +Z, up = +Y made orthogonal to it.
      const glm::dvec3 back = glm::normalize(glm::dvec3(world[2]));
      glm::dvec3 up = glm::dvec3(world[1]);
      up = glm::normalize(up - back * glm::dot(back, up));
      const glm::dvec3 right = glm::cross(up, back);
      const glm::mat4 frame(glm::vec4(glm::vec3(right), 0), glm::vec4(glm::vec3(up), 0), glm::vec4(glm::vec3(back), 0),
                            glm::vec4(glm::vec3(world[3]), 1));
      for (int k = 0; k < 4; ++k)
        if (!std::isfinite(frame[k].x) || !std::isfinite(frame[k].y) || !std::isfinite(frame[k].z))
          fail("the node transform gives no camera frame (zero scale?)");
      out.world_from_camera = frame;
    });
    scene_.cameras.push_back(out);
  }

  void place_light(int li, const glm::dmat4& world) {
    if (li < 0 || static_cast<std::size_t>(li) >= model_.lights.size())
      fail(fmt::format("KHR_lights_punctual: light {} out of range ({} lights)", li, model_.lights.size()));
    const tinygltf::Light& l = model_.lights[static_cast<std::size_t>(li)];
    PunctualLight out;
    out.name = l.name.empty() ? fmt::format("light {}", li) : l.name;
    in_context(named("light", static_cast<std::size_t>(li), l.name), [&] {
      if (l.type == "point") out.type = LightType::point;
      else if (l.type == "spot") out.type = LightType::spot;
      else if (l.type == "directional") out.type = LightType::directional;
      else fail(fmt::format("type '{}' is not point, spot or directional", l.type));
      out.color = vec3_of(l.color, glm::vec3(1.0f), 0.0, 1e30, "color");
      out.intensity = in_range(l.intensity, 0.0, 1e30, "intensity");
      out.range = in_range(l.range, 0.0, 1e30, "range");
      if (out.type == LightType::spot) {
        out.outer_cone_angle = in_range(l.spot.outerConeAngle, 0.0, std::numbers::pi / 2, "outerConeAngle");
        out.inner_cone_angle = in_range(l.spot.innerConeAngle, 0.0, out.outer_cone_angle, "innerConeAngle");
        if (!(out.inner_cone_angle < out.outer_cone_angle) && out.outer_cone_angle > 0.0f)
          fail("innerConeAngle must be less than outerConeAngle");
      }
      if (l.extras.IsObject() && l.extras.Has("radius")) {
        const double r = finite_number(l.extras.Get("radius"), "extras.radius");
        if (out.type != LightType::point) fail("extras.radius is only supported on point lights");
        out.radius = in_range(r, 0.0, 1e30, "extras.radius");
      }
      out.position = glm::vec3(world[3]);
      const glm::dvec3 d = glm::dmat3(world) * glm::dvec3(0, 0, -1);
      const double len = glm::length(d);
      if (!(len > 0.0) || !std::isfinite(len)) fail("the node transform gives no light direction (zero scale?)");
      out.direction = glm::vec3(d / len);
      if (!std::isfinite(out.position.x) || !std::isfinite(out.position.y) || !std::isfinite(out.position.z))
        fail("the light's position is not finite");
    });
    scene_.lights.push_back(out);
  }

  // ---- area lights and the environment --------------------------------------------------------

  void finish_lights() {
    for (std::size_t mi = 0; mi < scene_.meshes.size(); ++mi) {
      auto& prims = scene_.meshes[mi].primitives;
      for (std::size_t pi = 0; pi < prims.size(); ++pi) {
        Primitive& p = prims[pi];
        const Material& m = scene_.materials[static_cast<std::size_t>(p.material)];
        if (!m.emissive()) continue;
        p.area_light = true;
        double area = 0.0;
        for (std::size_t t = 0; t < p.indices.size(); t += 3) {
          const glm::dvec3 a(p.positions[p.indices[t]]), b(p.positions[p.indices[t + 1]]), c(p.positions[p.indices[t + 2]]);
          area += 0.5 * glm::length(glm::cross(b - a, c - a));
        }
        scene_.area_lights.push_back({static_cast<int>(mi), static_cast<int>(pi), m.emission(), static_cast<float>(area)});
      }
    }

    Environment& env = scene_.environment;
    if (options_.environment) {
      const auto& o = *options_.environment;
      if (o.color && !o.hdr_path.empty()) fail("environment: give a colour or an .hdr path, not both");
      if (o.color) {
        env.kind = Environment::Kind::constant;
        env.color = glm::vec3(in_range(o.color->x, 0.0, 1e30, "environment colour"),
                              in_range(o.color->y, 0.0, 1e30, "environment colour"),
                              in_range(o.color->z, 0.0, 1e30, "environment colour"));
      } else if (!o.hdr_path.empty()) {
        in_context(fmt::format("environment '{}'", o.hdr_path.string()), [&] {
          const std::vector<unsigned char> bytes = budget_.read(o.hdr_path);
          const import::ImageLimits limits{options_.max_image_width, options_.max_image_height, options_.max_image_pixels};
          import::decode_hdr(bytes, limits, env.width, env.height, env.rgb);
          env.kind = Environment::Kind::lat_long;
          env.hdr_path = o.hdr_path;
          env.color = glm::vec3(in_range(o.hdr_scale.x, 0.0, 1e30, "hdr scale"), in_range(o.hdr_scale.y, 0.0, 1e30, "hdr scale"),
                                in_range(o.hdr_scale.z, 0.0, 1e30, "hdr scale"));
        });
      } else {
        fail("environment: neither a colour nor an .hdr path");
      }
    } else if (!scene_.has_light()) {
      env.kind = Environment::Kind::constant;
      env.color = glm::vec3(kDefaultSkyRadiance);
      env.is_default_sky = true;
      scene_.warnings.push_back({ImportWarningCode::default_sky,
                                 "the scene has no light (no KHR_lights_punctual light, no emissive material, no environment): "
                                 "lit by the default uniform white sky (radiance 1)"});
    }
  }

  fs::path path_;
  const ImportOptions& options_;
  import::FileBudget budget_;
  tinygltf::Model model_;
  Scene scene_;
  std::map<std::pair<std::size_t, std::size_t>, std::optional<LocalPrimitive>> local_cache_;
  std::uint64_t image_pixels_ = 0;
  int default_material_ = -1;
  bool warned_morph_ = false;
  bool warned_skin_ = false;
};

} // namespace

Scene import_gltf(const std::filesystem::path& path, const ImportOptions& options) {
  try {
    return Importer(path, options).run();
  } catch (const std::bad_alloc&) {
    throw ImportError(fmt::format("{}: out of memory", path.filename().string()));
  } catch (const std::exception& e) {
    throw ImportError(fmt::format("{}: {}", path.filename().string(), e.what()));
  }
}

} // namespace slf::cook
