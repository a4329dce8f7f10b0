// SPDX-License-Identifier: Apache-2.0
// Draco decoding for KHR_draco_mesh_compression (draco_decode.h).
//
// based on: the KHR_draco_mesh_compression specification (the extension object's bufferView
// and attributes map from glTF semantics to Draco unique attribute ids; the primitive's
// accessors keep count, type and componentType of the decoded data); Draco's
// Decoder::DecodeMeshFromBuffer and PointAttribute::ConvertValue, which dequantizes and maps
// normalized integers to floats.
#include "draco_decode.h"

#include <stdexcept>

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>
#include <fmt/format.h>

#include "accessor_read.h"

namespace slf::cook::import {

DracoPrimitive decode_draco(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                            const tinygltf::Value& extension, std::size_t max_points, std::size_t max_indices) {
  const auto fail = [](const std::string& what) -> std::runtime_error {
    return std::runtime_error("KHR_draco_mesh_compression: " + what);
  };
  if (!extension.IsObject()) throw fail("the extension is not an object");
  const tinygltf::Value& view = extension.Get("bufferView");
  const tinygltf::Value& attributes = extension.Get("attributes");
  if (!view.IsInt()) throw fail("no integer 'bufferView'");
  if (!attributes.IsObject()) throw fail("no 'attributes' object");
  const std::span<const unsigned char> bytes = buffer_view_bytes(model, view.GetNumberAsInt());

  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) throw fail(fmt::format("bufferView {}: Draco decode failed: {}", view.GetNumberAsInt(),
                                            decoded.status().error_msg_string()));
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();

  DracoPrimitive out;
  out.num_points = mesh->num_points();
  if (out.num_points > max_points) throw fail(fmt::format("{} points exceed the cap {}", out.num_points, max_points));
  const std::size_t faces = mesh->num_faces();
  if (faces > max_indices / 3) throw fail(fmt::format("{} faces exceed the cap of {} indices", faces, max_indices));
  out.indices.reserve(faces * 3);
  for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
    const draco::Mesh::Face& face = mesh->face(f);
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t i = face[c].value();
      if (i >= out.num_points) throw fail(fmt::format("face {} corner {} = {} is not below {} points", f.value(), c, i, out.num_points));
      out.indices.push_back(i);
    }
  }

  for (const std::string& semantic : attributes.Keys()) {
    const tinygltf::Value& id = attributes.Get(semantic);
    if (!id.IsInt() || id.GetNumberAsInt() < 0) throw fail(fmt::format("attribute '{}': id is not a non-negative integer", semantic));
    const auto acc = primitive.attributes.find(semantic);
    if (acc == primitive.attributes.end())
      throw fail(fmt::format("attribute '{}' is not among the primitive's attributes", semantic));
    if (acc->second < 0 || static_cast<std::size_t>(acc->second) >= model.accessors.size())
      throw fail(fmt::format("attribute '{}': accessor {} out of range", semantic, acc->second));
    const int components = tinygltf::GetNumComponentsInType(
        static_cast<std::uint32_t>(model.accessors[static_cast<std::size_t>(acc->second)].type));
    if (components < 1 || components > 4) throw fail(fmt::format("attribute '{}': accessor type is not a vector", semantic));
    const draco::PointAttribute* attribute = mesh->GetAttributeByUniqueId(static_cast<std::uint32_t>(id.GetNumberAsInt()));
    if (attribute == nullptr) throw fail(fmt::format("attribute '{}': no Draco attribute with id {}", semantic, id.GetNumberAsInt()));
    DracoAttribute& a = out.attributes[semantic];
    a.components = components;
    a.values.assign(out.num_points * static_cast<std::size_t>(components), 0.0f);
    for (draco::PointIndex p(0); p < mesh->num_points(); ++p) {
      float* dst = a.values.data() + p.value() * static_cast<std::size_t>(components);
      if (!attribute->ConvertValue<float>(attribute->mapped_index(p), static_cast<std::int8_t>(components), dst))
        throw fail(fmt::format("attribute '{}': point {} cannot be converted", semantic, p.value()));
    }
  }
  return out;
}

} // namespace slf::cook::import
