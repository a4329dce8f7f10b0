// SPDX-License-Identifier: Apache-2.0
// The cooked scene: a copy of the input glTF whose mesh primitives reference the .slf asset
// through the vendor extension SLFKIT_surface_light_field (docs/cook.md gives its schema).
// The extension is listed in extensionsUsed, never in extensionsRequired, so an ordinary
// viewer ignores it and shows the original materials; a runtime that knows it decodes the
// surface light field instead.
//
// The copy is the input document itself, edited in place: every name, extras and extension of
// the input survives (key order too), and only the primitives of cooked objects gain the
// extension; those whose tangents the importer generated also gain them as TANGENT (accessors
// and buffer views after the input's, in the GLB's binary chunk or a new `<stem>.tangents.bin`),
// so that a runtime decodes in the bake's frames. A .gltf is written as .gltf with its external
// buffers and images copied beside it under the same relative URIs (they are inside the
// scene's folder: the importer checked); a .glb is written as .glb with the input's binary
// chunk (plus the tangents).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "slf/cook/import/scene.h"
#include "slf/cook/write/staged_file.h"
#include "slf/core/encoded_plane.h"

namespace slf::cook {

inline constexpr const char* kSlfGltfExtension = "SLFKIT_surface_light_field";

// `scene` as imported from scene.source; `objects[i]` is true when Scene::meshes[i] is object i
// of the asset (objects without samples are left out of the asset and keep no extension);
// `slf_uri` the asset's file name beside the output.
struct CookedGltfInput {
  const Scene* scene = nullptr;
  std::vector<bool> cooked;        // per Scene mesh
  std::vector<std::uint32_t> asset_object; // per Scene mesh: its object index in the asset
  std::string slf_uri;
  Method method = Method::ceob;
  int lod_levels = 1;
};

// Stages the cooked scene as `folder`/`stem`.glb for a GLB input, else `folder`/`stem`.gltf
// plus copies of its external resources in `folder`, as StagedFiles for the caller to commit;
// the scene is the first. Throws std::runtime_error naming the file on I/O failure and
// std::invalid_argument when a staged file would replace one of the input's own files (the
// output folder is the scene's folder).
std::vector<StagedFile> stage_cooked_gltf(const CookedGltfInput& input, const std::filesystem::path& folder,
                                          const std::string& stem);

} // namespace slf::cook
