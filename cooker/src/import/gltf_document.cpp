// SPDX-License-Identifier: Apache-2.0
// Loading the glTF document through tinygltf with guarded file access (gltf_document.h).
#include "gltf_document.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace slf::cook::import {
namespace fs = std::filesystem;
namespace {

using nlohmann::json;

// What tinygltf's callbacks may serve: its requested path string -> the approved file.
struct FileGate {
  std::map<std::string, fs::path> approved;
  FileBudget* budget = nullptr;
  std::optional<std::string> failure; // the first read failure, reported after tinygltf returns
};

bool gate_exists(const std::string& path, void* user) {
  return static_cast<FileGate*>(user)->approved.count(path) != 0;
}

std::string gate_expand(const std::string& path, void*) { return path; }

bool gate_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto* gate = static_cast<FileGate*>(user);
  const auto it = gate->approved.find(path);
  if (it == gate->approved.end()) {
    if (err) *err = "not an approved file";
    return false;
  }
  try {
    *out = gate->budget->read(it->second);
    return true;
  } catch (const std::exception& e) {
    if (!gate->failure) gate->failure = e.what();
    if (err) *err = e.what();
    return false;
  }
}

bool gate_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "the importer never writes files";
  return false;
}

// Keeps URI images encoded for image_decode.cpp; bufferView images are read later, after the
// importer has checked the bufferView's range (tinygltf 2.7.0 passes their bytes unchecked).
bool keep_encoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                  const unsigned char* bytes, int size, void*) {
  if (image->bufferView >= 0) return true;
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

int json_depth(const json& root) {
  int deepest = 0;
  std::vector<std::pair<const json*, int>> stack{{&root, 1}};
  while (!stack.empty()) {
    const auto [j, d] = stack.back();
    stack.pop_back();
    deepest = std::max(deepest, d);
    if (j->is_structured())
      for (const json& child : *j) stack.emplace_back(&child, d + 1);
  }
  return deepest;
}

std::string string_or(const json& o, const char* key, std::string fallback) {
  const auto it = o.find(key);
  return (it != o.end() && it->is_string()) ? it->get<std::string>() : fallback;
}

std::string element_name(const char* kind, std::size_t i, const json& o) {
  const std::string name = string_or(o, "name", "");
  return name.empty() ? fmt::format("{} {}", kind, i) : fmt::format("{} {} '{}'", kind, i, name);
}

std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  std::replace(s.begin(), s.end(), '\n', ';');
  return s;
}

// Checks the JSON and approves its external files; returns the gate for tinygltf.
void prescan(const json& doc, const fs::path& folder, const ImportOptions& options, FileGate& gate,
             std::vector<ImportWarning>& warnings) {
  if (!doc.is_object()) throw std::runtime_error("the JSON root is not an object");
  const int depth = json_depth(doc);
  if (depth > options.max_json_depth)
    throw std::runtime_error(fmt::format("JSON nesting depth {} exceeds max_json_depth = {}", depth, options.max_json_depth));

  const auto asset = doc.find("asset");
  if (asset == doc.end() || !asset->is_object()) throw std::runtime_error("no 'asset' object");
  const std::string version = string_or(*asset, "version", "");
  if (version.rfind("2.", 0) != 0)
    throw std::runtime_error(fmt::format("asset.version '{}': only glTF 2.x is supported", version));

  const auto string_list = [&](const char* key) {
    std::vector<std::string> out;
    const auto it = doc.find(key);
    if (it == doc.end()) return out;
    if (!it->is_array()) throw std::runtime_error(fmt::format("'{}' is not an array", key));
    for (const json& e : *it) {
      if (!e.is_string()) throw std::runtime_error(fmt::format("'{}' holds a non-string", key));
      out.push_back(e.get<std::string>());
    }
    return out;
  };
  for (const std::string& ext : string_list("extensionsRequired"))
    if (!extension_supported(ext))
      throw std::runtime_error(fmt::format("extensionsRequired lists '{}', which the importer does not support", ext));
  for (const std::string& ext : string_list("extensionsUsed"))
    if (!extension_supported(ext))
      warnings.push_back({ImportWarningCode::unsupported_extension,
                          fmt::format("extension '{}' is used but not supported: ignored", ext)});

  // tinygltf asks for JoinPath(base_dir, urldecode(uri)); base_dir is folder.string().
  std::string base = folder.string();
  if (base.empty() || base.back() != '/') base += '/';
  const auto approve = [&](const char* kind, const char* array) {
    const auto it = doc.find(array);
    if (it == doc.end()) return;
    if (!it->is_array()) throw std::runtime_error(fmt::format("'{}' is not an array", array));
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& o = (*it)[i];
      if (!o.is_object()) throw std::runtime_error(fmt::format("{} {} is not an object", kind, i));
      const auto u = o.find("uri");
      if (u == o.end()) continue;
      if (!u->is_string()) throw std::runtime_error(fmt::format("{}: 'uri' is not a string", element_name(kind, i, o)));
      const std::string uri = u->get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue; // decoded by tinygltf from the JSON itself
      try {
        gate.approved[base + tinygltf_urldecode(uri)] = resolve_in_folder(folder, uri);
      } catch (const std::exception& e) {
        throw std::runtime_error(fmt::format("{}: {}", element_name(kind, i, o), e.what()));
      }
    }
  };
  approve("buffer", "buffers");
  approve("image", "images");
}

// tinygltf 2.7.0 built without its Draco code insists that every primitive's index accessor
// has a bufferView, which a Draco primitive's does not (its indices are in the Draco stream).
// Draco primitives take their indices from draco_decode.cpp, so their "indices" are dropped
// from the JSON tinygltf sees. Returns whether anything changed.
bool drop_draco_indices(json& doc) {
  bool changed = false;
  const auto meshes = doc.find("meshes");
  if (meshes == doc.end() || !meshes->is_array()) return false;
  for (json& mesh : *meshes) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (json& prim : mesh["primitives"]) {
      if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object()) continue;
      if (prim["extensions"].contains("KHR_draco_mesh_compression") && prim.contains("indices")) {
        prim.erase("indices");
        changed = true;
      }
    }
  }
  return changed;
}

} // namespace

bool extension_supported(const std::string& name) {
  return std::any_of(std::begin(kSupportedExtensions), std::end(kSupportedExtensions),
                     [&](const char* s) { return name == s; });
}

tinygltf::Model load_document(std::span<const unsigned char> bytes, bool glb_name, const fs::path& folder,
                              const ImportOptions& options, FileBudget& budget,
                              std::vector<ImportWarning>& warnings) {
  const bool binary = is_glb(bytes) || glb_name;
  std::span<const unsigned char> json_bytes = bytes;
  GlbChunks chunks;
  if (binary) {
    chunks = parse_glb(bytes);
    json_bytes = chunks.json;
  }
  if (json_bytes.size() > options.max_json_bytes)
    throw std::runtime_error(fmt::format("the JSON has {} bytes, over the cap max_json_bytes = {}", json_bytes.size(),
                                         options.max_json_bytes));
  if (bytes.size() > 0xFFFFFFFFu) throw std::runtime_error("files of 4 GiB or more are not supported");

  json doc;
  try {
    doc = json::parse(json_bytes.begin(), json_bytes.end());
  } catch (const json::exception& e) {
    throw std::runtime_error(fmt::format("invalid JSON: {}", e.what()));
  }
  FileGate gate;
  gate.budget = &budget;
  prescan(doc, folder, options, gate, warnings);
  std::vector<unsigned char> rewritten;
  if (drop_draco_indices(doc)) {
    const std::string text = doc.dump();
    rewritten = binary ? make_glb(text, chunks.bin) : std::vector<unsigned char>(text.begin(), text.end());
    bytes = rewritten;
    json_bytes = rewritten;
  }

  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&gate_exists, &gate_expand, &gate_read, &gate_write, &gate});
  loader.SetImageLoader(&keep_encoded, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()),
                                              folder.string())
                : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(json_bytes.data()),
                                             static_cast<unsigned>(json_bytes.size()), folder.string());
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("glTF parse failed: {}", e.what()));
  }
  if (gate.failure) throw std::runtime_error(*gate.failure);
  if (!ok) throw std::runtime_error(fmt::format("glTF parse failed: {}", one_line(err.empty() ? "unknown error" : err)));
  return model;
}

} // namespace slf::cook::import
