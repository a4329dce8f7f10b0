// SPDX-License-Identifier: Apache-2.0
// The reference renderer behind `slf-render`: a pinhole view of a scene with the bake's own
// path tracer, so its images are the ground truth for image-space PSNR of decoded SLFs.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>

#include <glm/vec3.hpp>

#include "slf/cook/common/progress.h"
#include "slf/cook/trace/path_tracer.h"
#include "slf/cook/render/image_io.h"
#include "slf/cook/import/camera.h"
#include "slf/cook/import/scene.h"

namespace slf::cook {

struct RenderParams {
  int width = 512;
  int height = 512;
  int spp = 64; // paths per pixel, stratified over the pixel
  std::uint64_t seed = 1;
  int threads = 0; // 0: all cores; the image does not depend on it
};

// Progress (common/progress.h): stage "render", `done` of `total` rows, after each finished row,
// from the calling thread; return false to cancel (render_view then throws Cancelled).

// Renders linear radiance. Each pixel has its own random stream (derive_seed(seed, pixel)),
// so the result is bit-identical for any thread count. Throws std::invalid_argument for a size
// or spp out of range (1..16384 per side, 1..1048576 spp) or a degenerate camera.
RgbImage render_view(const PathTracer& tracer, const PinholeCamera& camera, const RenderParams& params,
                     const Progress& progress = {});

} // namespace slf::cook
