// SPDX-License-Identifier: Apache-2.0
// A reference view of a glTF scene, end to end: the library function behind `slf-render`
// (STYLE.md 1), and what the editor's reference view and the reproduction scripts call.
#pragma once

#include <filesystem>
#include <optional>

#include "slf/cook/common/cook_error.h"
#include "slf/cook/common/progress.h"
#include "slf/cook/import/gltf_import.h"
#include "slf/cook/render/render.h"

namespace slf::cook {

struct RenderSettings {
  std::filesystem::path scene; // .gltf or .glb
  // The view, in this order of precedence: `view` when set; else the scene's glTF camera
  // `camera` when set (perspective only); else the scene's first camera if it is perspective;
  // else framing_camera() of the scene's bounds.
  std::optional<PinholeCamera> view;
  std::optional<int> camera;
  RenderParams params;
  ImportOptions import;
};

struct RenderedScene {
  RgbImage image;
  PinholeCamera view; // the camera used
  double seconds = 0.0;
};

// Imports the scene, builds the path tracer and renders the view. Throws CookError
// (invalid_input naming the scene for a bad scene; invalid_arguments for a camera that does not
// exist or a size or spp out of range) or Cancelled (progress: stage "render", rows).
RenderedScene render_scene(const RenderSettings& settings, const Progress& progress = {});

} // namespace slf::cook
