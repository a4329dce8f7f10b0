// SPDX-License-Identifier: Apache-2.0
// glTF images, textures and materials into the Scene (importer.h): the metallic-roughness
// model with its extensions, and slfkit's own material extras (docs/import.md).
#include "importer.h"

namespace slf::cook::import {

void Importer::load_image(std::size_t i) {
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

Wrap Importer::wrap_of(int mode) {
  switch (mode) {
  case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Wrap::clamp_to_edge;
  case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Wrap::mirrored_repeat;
  case TINYGLTF_TEXTURE_WRAP_REPEAT: return Wrap::repeat;
  default: fail(fmt::format("sampler wrap mode {} is not a glTF wrap mode", mode));
  }
}

TextureRef Importer::texture(int index, int texcoord, bool srgb, const char* slot) {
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

TextureRef Importer::texture_from_value(const tinygltf::Value& info, bool srgb, const char* slot) {
  if (!info.IsObject()) fail(fmt::format("{} is not an object", slot));
  const tinygltf::Value& index = info.Get("index");
  if (!index.IsInt()) fail(fmt::format("{}: no integer 'index'", slot));
  const tinygltf::Value& tc = info.Get("texCoord");
  const int texcoord = tc.IsInt() ? tc.GetNumberAsInt() : 0;
  return texture(index.GetNumberAsInt(), texcoord, srgb, slot);
}

Material Importer::material(std::size_t i) {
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

  for (const auto& entry : m.extensions) {
    // Not a structured binding: clang 14 (the sanitizer build) cannot capture one in a lambda.
    const std::string& name = entry.first;
    const tinygltf::Value& ext = entry.second;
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
void Importer::material_extras(const tinygltf::Value& extras, Material& out) {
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

int Importer::default_material() {
  if (default_material_ < 0) {
    Material m;
    m.name = "default";
    default_material_ = static_cast<int>(model_.materials.size());
    scene_.materials.push_back(m);
  }
  return default_material_;
}

} // namespace slf::cook::import
