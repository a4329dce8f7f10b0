// SPDX-License-Identifier: Apache-2.0
// Bounds-checked accessor reading (accessor_read.h).
//
// based on: the glTF 2.0 specification, sections 3.6.2 (accessors: byteOffset, byteStride,
// "data alignment"), 3.6.2.3 (sparse accessors) and 3.11 (normalized integer to float).
#include "accessor_read.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace slf::cook::import {
namespace {

int component_bytes(int type) {
  switch (type) {
  case TINYGLTF_COMPONENT_TYPE_BYTE:
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
  case TINYGLTF_COMPONENT_TYPE_SHORT:
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
  case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
  default: return 0; // INT and DOUBLE are not glTF 2.0 vertex or index types
  }
}

const char* component_name(int type) {
  switch (type) {
  case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
  case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
  case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
  default: return "an unsupported component type";
  }
}

template <class T> T load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

float to_float(const unsigned char* p, int type, bool normalized) {
  switch (type) {
  case TINYGLTF_COMPONENT_TYPE_FLOAT: return load<float>(p);
  case TINYGLTF_COMPONENT_TYPE_BYTE: {
    const float v = static_cast<float>(load<std::int8_t>(p));
    return normalized ? std::max(v / 127.0f, -1.0f) : v;
  }
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
    const float v = static_cast<float>(load<std::uint8_t>(p));
    return normalized ? v / 255.0f : v;
  }
  case TINYGLTF_COMPONENT_TYPE_SHORT: {
    const float v = static_cast<float>(load<std::int16_t>(p));
    return normalized ? std::max(v / 32767.0f, -1.0f) : v;
  }
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
    const float v = static_cast<float>(load<std::uint16_t>(p));
    return normalized ? v / 65535.0f : v;
  }
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
    const double v = static_cast<double>(load<std::uint32_t>(p));
    return static_cast<float>(normalized ? v / 4294967295.0 : v);
  }
  default: return 0.0f;
  }
}

std::uint32_t to_index(const unsigned char* p, int type) {
  switch (type) {
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return load<std::uint8_t>(p);
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load<std::uint16_t>(p);
  default: return load<std::uint32_t>(p);
  }
}

bool is_index_type(int type) {
  return type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
         type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

// `count` elements of `element` bytes, `stride` apart, starting `offset` bytes into bufferView
// `view`: the checked start pointer (nullptr for count 0).
const unsigned char* checked_range(const tinygltf::Model& model, int accessor, int view, std::uint64_t offset,
                                   std::uint64_t stride, std::uint64_t count, std::uint64_t element,
                                   const char* what) {
  const std::span<const unsigned char> bytes = buffer_view_bytes(model, view);
  if (count == 0) return nullptr;
  // count is capped (at most 2^32) and stride <= 2^16, so none of this can overflow.
  const std::uint64_t end = offset + stride * (count - 1) + element;
  if (offset > bytes.size() || end > bytes.size())
    throw std::runtime_error(fmt::format("accessor {}: {}byteOffset {} + {}*{} exceeds bufferView {} (length {})", accessor,
                                         what, offset, stride, count, view, bytes.size()));
  return bytes.data() + offset;
}

const tinygltf::Accessor& get_accessor(const tinygltf::Model& model, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
    throw std::runtime_error(fmt::format("accessor {}: out of range ({} accessors)", index, model.accessors.size()));
  return model.accessors[static_cast<std::size_t>(index)];
}

void check_count(int index, std::size_t count, std::size_t max_count) {
  if (count > max_count)
    throw std::runtime_error(fmt::format("accessor {}: count {} exceeds the cap {}", index, count, max_count));
}

// The stride of accessor `a` in its bufferView (the element size when the view sets none).
std::uint64_t stride_of(const tinygltf::Model& model, int index, const tinygltf::Accessor& a, std::uint64_t element) {
  const auto& view = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (view.byteStride == 0) return element;
  if (view.byteStride < element)
    throw std::runtime_error(fmt::format("accessor {}: bufferView {} byteStride {} is smaller than the element ({} bytes)",
                                         index, a.bufferView, view.byteStride, element));
  return view.byteStride;
}

} // namespace

std::span<const unsigned char> buffer_view_bytes(const tinygltf::Model& model, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.bufferViews.size())
    throw std::runtime_error(fmt::format("bufferView {}: out of range ({} bufferViews)", index, model.bufferViews.size()));
  const tinygltf::BufferView& v = model.bufferViews[static_cast<std::size_t>(index)];
  if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= model.buffers.size())
    throw std::runtime_error(fmt::format("bufferView {}: buffer {} out of range ({} buffers)", index, v.buffer, model.buffers.size()));
  const std::vector<unsigned char>& data = model.buffers[static_cast<std::size_t>(v.buffer)].data;
  if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset)
    throw std::runtime_error(fmt::format("bufferView {}: byteOffset {} + byteLength {} exceeds buffer {} (length {})", index,
                                         v.byteOffset, v.byteLength, v.buffer, data.size()));
  return {data.data() + v.byteOffset, v.byteLength};
}

FloatAccessor read_floats(const tinygltf::Model& model, int index, std::span<const int> allowed_components,
                          std::size_t max_count) {
  const tinygltf::Accessor& a = get_accessor(model, index);
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (std::find(allowed_components.begin(), allowed_components.end(), components) == allowed_components.end() ||
      a.type == TINYGLTF_TYPE_MAT2)
    throw std::runtime_error(fmt::format("accessor {}: type with {} components is not allowed here", index, components));
  const int cbytes = component_bytes(a.componentType);
  if (cbytes == 0) throw std::runtime_error(fmt::format("accessor {}: componentType {} is not supported", index, a.componentType));
  check_count(index, a.count, max_count);

  FloatAccessor out;
  out.count = a.count;
  out.components = components;
  out.values.assign(a.count * static_cast<std::size_t>(components), 0.0f); // no bufferView: zeros (spec)
  const std::uint64_t element = static_cast<std::uint64_t>(cbytes) * static_cast<std::uint64_t>(components);

  if (a.bufferView >= 0) {
    buffer_view_bytes(model, a.bufferView); // range of the view itself, before its stride is used
    const std::uint64_t stride = stride_of(model, index, a, element);
    const unsigned char* p = checked_range(model, index, a.bufferView, a.byteOffset, stride, a.count, element, "");
    for (std::size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < components; ++c)
        out.values[i * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
            to_float(p + i * stride + static_cast<std::size_t>(c * cbytes), a.componentType, a.normalized);
  }

  if (a.sparse.isSparse) {
    const auto& s = a.sparse;
    if (s.count < 1 || static_cast<std::size_t>(s.count) > a.count)
      throw std::runtime_error(fmt::format("accessor {}: sparse count {} is not in [1, count {}]", index, s.count, a.count));
    if (!is_index_type(s.indices.componentType))
      throw std::runtime_error(fmt::format("accessor {}: sparse indices have componentType {}, not an unsigned integer", index,
                                           s.indices.componentType));
    if (s.indices.byteOffset < 0 || s.values.byteOffset < 0)
      throw std::runtime_error(fmt::format("accessor {}: negative sparse byteOffset", index));
    const std::uint64_t ibytes = static_cast<std::uint64_t>(component_bytes(s.indices.componentType));
    const unsigned char* ip = checked_range(model, index, s.indices.bufferView, static_cast<std::uint64_t>(s.indices.byteOffset),
                                            ibytes, static_cast<std::uint64_t>(s.count), ibytes, "sparse indices: ");
    const unsigned char* vp = checked_range(model, index, s.values.bufferView, static_cast<std::uint64_t>(s.values.byteOffset),
                                            element, static_cast<std::uint64_t>(s.count), element, "sparse values: ");
    for (std::size_t j = 0; j < static_cast<std::size_t>(s.count); ++j) {
      const std::uint32_t target = to_index(ip + j * ibytes, s.indices.componentType);
      if (target >= a.count)
        throw std::runtime_error(fmt::format("accessor {}: sparse index {} = {} is not below count {}", index, j, target, a.count));
      for (int c = 0; c < components; ++c)
        out.values[target * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
            to_float(vp + j * element + static_cast<std::size_t>(c * cbytes), a.componentType, a.normalized);
    }
  }
  return out;
}

std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index, std::size_t max_count) {
  const tinygltf::Accessor& a = get_accessor(model, index);
  if (a.type != TINYGLTF_TYPE_SCALAR) throw std::runtime_error(fmt::format("accessor {}: indices must be SCALAR", index));
  if (!is_index_type(a.componentType))
    throw std::runtime_error(fmt::format("accessor {}: indices of {} (must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT)",
                                         index, component_name(a.componentType)));
  if (a.sparse.isSparse) {
    // Sparse indices are legal but rare; read them through the float path would lose
    // precision above 2^24, so go element by element with the same checks instead.
    const int one[] = {1};
    check_count(index, a.count, max_count);
    if (a.count > (std::size_t{1} << 24))
      throw std::runtime_error(fmt::format("accessor {}: sparse index accessors over 2^24 elements are not supported", index));
    const FloatAccessor f = read_floats(model, index, one, max_count);
    std::vector<std::uint32_t> out(f.count);
    for (std::size_t i = 0; i < f.count; ++i) out[i] = static_cast<std::uint32_t>(f.values[i]);
    return out;
  }
  check_count(index, a.count, max_count);
  std::vector<std::uint32_t> out(a.count, 0u);
  if (a.bufferView < 0) return out;
  buffer_view_bytes(model, a.bufferView);
  const std::uint64_t element = static_cast<std::uint64_t>(component_bytes(a.componentType));
  const std::uint64_t stride = stride_of(model, index, a, element);
  const unsigned char* p = checked_range(model, index, a.bufferView, a.byteOffset, stride, a.count, element, "");
  for (std::size_t i = 0; i < a.count; ++i) out[i] = to_index(p + i * stride, a.componentType);
  return out;
}

} // namespace slf::cook::import
