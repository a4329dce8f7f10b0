// SPDX-License-Identifier: Apache-2.0
// A cooked glTF scene as the viewer and the editor show it: its geometry (imported with the
// importer the bake used, so triangles, normals and tangents are exactly the bake's), the
// .slf asset its SLFKIT_surface_light_field extension references, and which asset object and
// part each primitive is (docs/cook.md, "The cooked glTF").
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "slf/cook/import/scene.h"
#include "slf/core/encoded_plane.h"
#include "slf/core/method.h"
#include "slf/gl/gl_result.h"

namespace slf::view {

struct PrimitiveBinding {
  int object = -1;                 // asset object, -1: not in the asset (the glTF material draws)
  int part = 0;                    // the primitive's position within its object
  std::uint64_t vertex_offset = 0; // vertex placement: the object's lookup entry of vertex 0
};

struct CookedScene {
  std::filesystem::path gltf;      // the cooked .gltf / .glb
  cook::Scene scene;
  std::filesystem::path slf;       // the asset of `method`
  Method method = Method::ceob;
  int lod_levels = 1;
  std::vector<std::vector<PrimitiveBinding>> bindings; // [scene mesh][primitive]
  // Every method whose asset sits beside the cooked scene (<stem>.<method>.slf, as slf-cook
  // writes for several methods), for switching.
  std::vector<Method> methods;
  std::filesystem::path slf_of(Method m) const;
};

// Loads `gltf`; with `method`, the sibling asset of that method instead of the one referenced.
// Fails with a message naming the file: not a cooked scene (no extension), an asset or method
// that does not exist, a bad glTF.
gl::GlResult<CookedScene> load_cooked_scene(const std::filesystem::path& gltf, std::optional<Method> method = {});

} // namespace slf::view
