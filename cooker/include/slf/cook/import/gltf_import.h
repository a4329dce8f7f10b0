// SPDX-License-Identifier: Apache-2.0
// glTF 2.0 import: a .gltf (with .bin files, images and data: URIs) or a .glb, optionally
// Draco-compressed, into a world-space Scene (scene.h). docs/import.md lists what is
// supported, the material and light conventions (extras keys), the caps and the warnings.
//
// Safe on untrusted input: every file read stays inside the folder of the scene file (after
// percent-decoding, normalisation and symlink resolution), sizes and counts are capped before
// anything is allocated from them, every accessor, bufferView, index and image is bounds-checked
// before it is read, and images are PNG or JPEG only, with dimension limits checked from
// their headers before decoding. (The Draco decoder itself is trusted with the bytes of a
// bounds-checked bufferView; its output is checked against the caps and the index ranges.)
//
// Thread safety: import_gltf may run on several threads at once (it keeps no global state).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include <glm/vec3.hpp>

#include "slf/cook/import/scene.h"

namespace slf::cook {

// Every import failure. what() starts with the scene file's name and names the element:
// "Box.gltf: mesh 'Floor' primitive 0: accessor 3: byteOffset 64 + 12*24 exceeds bufferView 2
// (length 200)".
class ImportError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// How normals are made for a primitive without NORMAL.
enum class MissingNormals {
  // Area-weighted average of the faces sharing each vertex index: smooth where the file shares
  // vertices, flat where it does not (a 24-vertex cube gets face normals).
  area_weighted,
  // The glTF 2.0 spec's rule: flat face normals, each triangle gets its own three vertices.
  flat,
};

struct ImportOptions {
  // Caps. A file beyond any of them is an ImportError naming the cap, never a partial scene.
  std::uint64_t max_file_bytes = std::uint64_t{1} << 30;        // any one file read
  std::uint64_t max_total_bytes = std::uint64_t{2} << 30;       // all files read together
  std::uint64_t max_json_bytes = std::uint64_t{64} << 20;       // the glTF JSON
  int max_json_depth = 64;                                       // JSON nesting
  std::size_t max_vertices_per_primitive = std::size_t{1} << 24; // accessor counts
  std::size_t max_indices_per_primitive = std::size_t{3} << 25;
  std::size_t max_total_triangles = std::size_t{1} << 27;       // after instancing
  std::size_t max_nodes = 1 << 20;                              // node instances visited
  int max_image_width = 16384;
  int max_image_height = 16384;
  std::uint64_t max_image_pixels = std::uint64_t{1} << 26;      // width * height
  std::uint64_t max_total_image_pixels = std::uint64_t{1} << 28;

  // The spec's flat normals by default: slfkit shades a file the way other viewers do.
  MissingNormals missing_normals = MissingNormals::flat;

  // The caller's environment (slf-cook --environment). Replaces whatever the scene implies;
  // without it a scene that has no light at all gets the default uniform white sky.
  struct EnvironmentOverride {
    std::optional<glm::vec3> color;             // constant radiance, finite and >= 0
    std::filesystem::path hdr_path;             // a lat-long Radiance .hdr (trusted path)
    glm::vec3 hdr_scale{1.0f};
  };
  std::optional<EnvironmentOverride> environment;
};

// The radiance of the default sky (docs/import.md): uniform white, 1 in every channel.
inline constexpr float kDefaultSkyRadiance = 1.0f;

// Imports `path` (.gltf or .glb; the format is told by the file's first bytes). Returns the
// scene with its warnings; throws ImportError on any failure (the file is unreadable or
// malformed, an element is out of range, a cap is exceeded, a URI leaves the folder, an
// extension in extensionsRequired is unsupported). Reads only `path`, files under its folder,
// and options.environment->hdr_path.
Scene import_gltf(const std::filesystem::path& path, const ImportOptions& options = {});

} // namespace slf::cook
