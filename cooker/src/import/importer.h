// SPDX-License-Identifier: Apache-2.0
// The glTF importer's state and its parts, one file per concept: gltf_import.cpp (the
// document, the order of work, import_gltf), import_materials.cpp (images, textures,
// materials), import_primitives.cpp (decoding mesh primitives), import_nodes.cpp (the node
// hierarchy, mesh instances, cameras, punctual lights), import_lights.cpp (area lights and the
// environment). Private to the importer (docs/import.md describes what it does).
#pragma once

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

namespace slf::cook::import {

namespace fs = std::filesystem;

[[noreturn]] inline void fail(const std::string& what) { throw std::runtime_error(what); }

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

inline std::string named(const char* kind, std::size_t index, const std::string& name) {
  return name.empty() ? fmt::format("{} {}", kind, index) : fmt::format("{} '{}'", kind, name);
}

inline double finite_number(const tinygltf::Value& v, const char* key) {
  if (!v.IsNumber()) fail(fmt::format("'{}' is not a number", key));
  const double d = v.GetNumberAsDouble();
  if (!std::isfinite(d)) fail(fmt::format("'{}' is not finite", key));
  return d;
}

inline float in_range(double v, double lo, double hi, const char* what) {
  if (!std::isfinite(v) || v < lo || v > hi) fail(fmt::format("{} = {} is not in [{}, {}]", what, v, lo, hi));
  return static_cast<float>(v);
}

inline glm::vec3 vec3_of(const std::vector<double>& v, glm::vec3 fallback, double lo, double hi, const char* what) {
  if (v.empty()) return fallback;
  if (v.size() != 3) fail(fmt::format("{} has {} components, not 3", what, v.size()));
  return {in_range(v[0], lo, hi, what), in_range(v[1], lo, hi, what), in_range(v[2], lo, hi, what)};
}

inline glm::vec3 vec3_of(const tinygltf::Value& v, double lo, double hi, const char* what) {
  if (!v.IsArray() || v.ArrayLen() != 3) fail(fmt::format("{} is not an array of 3 numbers", what));
  glm::vec3 out;
  for (int c = 0; c < 3; ++c) out[c] = in_range(finite_number(v.Get(c), what), lo, hi, what);
  return out;
}

// Imports one file: construct it, then run() once.
class Importer {
public:
  Importer(const fs::path& path, const ImportOptions& options);
  Scene run();

private:
  // ---- the order of work (gltf_import.cpp)
  std::string image_name(std::size_t i) const;

  // ---- images and textures (import_materials.cpp)
  void load_image(std::size_t i);
  static Wrap wrap_of(int mode);
  TextureRef texture(int index, int texcoord, bool srgb, const char* slot);
  TextureRef texture_from_value(const tinygltf::Value& info, bool srgb, const char* slot);

  // ---- materials (import_materials.cpp)
  Material material(std::size_t i);
  // slfkit's own keys in a material's extras (docs/import.md). Keys that start with "slf_"
  // but are not known are errors: a typo must not silently give a plain material.
  static void material_extras(const tinygltf::Value& extras, Material& out);
  int default_material();

  // ---- primitives (import_primitives.cpp)
  std::string primitive_name(std::size_t mesh, std::size_t prim) const;
  // Decodes mesh `mi` primitive `pi` in local space; nullopt when it is skipped (points or
  // lines). Cached: instancing a mesh on several nodes decodes it once.
  const std::optional<LocalPrimitive>& local_primitive(std::size_t mi, std::size_t pi);
  std::optional<LocalPrimitive> decode_primitive(std::size_t mi, std::size_t pi);

  // ---- the node hierarchy (import_nodes.cpp)
  static glm::dmat4 local_matrix(const tinygltf::Node& n);
  void traverse();
  // Instances node `ni`'s mesh, camera and light at `world`. Mesh errors name the mesh and
  // primitive (each is decoded once, whichever node uses it); the rest names the node.
  void place(std::size_t ni, const glm::dmat4& world, const std::string& where);
  void place_mesh(std::size_t ni, const glm::dmat4& world);
  void note(const Primitive& prim, const BuildReport& r);
  void place_camera(std::size_t ni, const glm::dmat4& world);
  void place_light(int li, const glm::dmat4& world);

  // ---- area lights and the environment (import_lights.cpp)
  void finish_lights();

  fs::path path_;
  const ImportOptions& options_;
  FileBudget budget_;
  tinygltf::Model model_;
  Scene scene_;
  std::map<std::pair<std::size_t, std::size_t>, std::optional<LocalPrimitive>> local_cache_;
  std::uint64_t image_pixels_ = 0;
  int default_material_ = -1;
  bool warned_morph_ = false;
  bool warned_skin_ = false;
};

} // namespace slf::cook::import
