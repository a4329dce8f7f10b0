// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/render/render_scene.h"

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

#include "slf/cook/trace/embree_scene.h"
#include "slf/cook/trace/lights.h"
#include "slf/cook/trace/path_tracer.h"

namespace slf::cook {

RenderedScene render_scene(const RenderSettings& s, const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const std::string file = s.scene.string();
  Scene scene;
  try {
    scene = import_gltf(s.scene, s.import);
  } catch (const ImportError& e) {
    // The importer's message starts with the file's name.
    throw CookError(CookErrorKind::invalid_input, "", "", e.what());
  }
  RenderedScene out;
  try {
    const EmbreeScene geometry(scene);
    const Lights lights(geometry);
    const PathTracer tracer(geometry, lights);
    try {
      out.view = choose_camera(scene, s.view, s.camera, geometry.bounds_lo(), geometry.bounds_hi());
    } catch (const std::invalid_argument& e) {
      throw CookError(CookErrorKind::invalid_arguments, file, "camera", e.what());
    }
    try {
      out.image = render_view(tracer, out.view, s.params, progress);
    } catch (const std::invalid_argument& e) {
      throw CookError(CookErrorKind::invalid_arguments, file, "render", e.what());
    }
  } catch (const std::invalid_argument& e) { // the scene's geometry or lights
    throw CookError(CookErrorKind::invalid_input, file, "", e.what());
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

} // namespace slf::cook
