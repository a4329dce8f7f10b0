// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/render/render.h"

#include <atomic>
#include <cmath>
#include <mutex>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "slf/cook/common/random.h"

namespace slf::cook {

RgbImage render_view(const PathTracer& tracer, const PinholeCamera& camera, const RenderParams& params,
                     const Progress& progress) {
  if (params.width < 1 || params.width > 16384 || params.height < 1 || params.height > 16384)
    throw std::invalid_argument(fmt::format("image size {}x{} is out of range [1, 16384] per side", params.width, params.height));
  if (params.spp < 1 || params.spp > (1 << 20))
    throw std::invalid_argument(fmt::format("spp = {} is out of range [1, 1048576]", params.spp));
  if (!(camera.vertical_fov > 0.0f && camera.vertical_fov < 3.1f))
    throw std::invalid_argument(fmt::format("vertical field of view {} rad is out of range (0, 3.1)", camera.vertical_fov));
  const glm::vec3 forward = camera.look_at - camera.position;
  if (!(glm::length(forward) > 0.0f) || !(glm::length(glm::cross(forward, camera.up)) > 1e-6f * glm::length(forward)))
    throw std::invalid_argument("camera: look-from equals look-at, or the up vector is parallel to the view direction");
  const glm::vec3 w = glm::normalize(forward);
  const glm::vec3 u = glm::normalize(glm::cross(w, camera.up)); // right
  const glm::vec3 v = glm::cross(u, w);                            // up
  const float tan_half = std::tan(0.5f * camera.vertical_fov);
  const float aspect = static_cast<float>(params.width) / static_cast<float>(params.height);

  RgbImage image;
  image.width = params.width;
  image.height = params.height;
  image.pixels.assign(static_cast<std::size_t>(params.width) * static_cast<std::size_t>(params.height), glm::vec3(0.0f));
  // Stratify the pixel into a g x g grid (g = ceil(sqrt(spp))) and jitter within strata.
  const int grid = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(params.spp))));

  std::atomic<int> rows_done{0};
  std::atomic<bool> cancelled{false};
  std::mutex progress_mutex;
  tbb::task_arena arena(params.threads > 0 ? params.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(0, params.height, [&](int y) {
      if (cancelled.load()) return;
      for (int x = 0; x < params.width; ++x) {
        const auto pixel = static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(params.width) + static_cast<std::uint64_t>(x);
        Rng rng(derive_seed(params.seed, pixel));
        glm::vec3 sum(0.0f);
        for (int s = 0; s < params.spp; ++s) {
          const float sx = (static_cast<float>(s % grid) + static_cast<float>(rng.uniform())) / static_cast<float>(grid);
          const float sy = (static_cast<float>((s / grid) % grid) + static_cast<float>(rng.uniform())) / static_cast<float>(grid);
          const float px = (2.0f * (static_cast<float>(x) + sx) / static_cast<float>(params.width) - 1.0f) * tan_half * aspect;
          const float py = (1.0f - 2.0f * (static_cast<float>(y) + sy) / static_cast<float>(params.height)) * tan_half;
          Ray ray;
          ray.origin = camera.position;
          ray.direction = glm::normalize(w + px * u + py * v);
          sum += tracer.radiance(ray, rng);
        }
        image.at(x, y) = sum / static_cast<float>(params.spp);
      }
      const int done = ++rows_done;
      if (progress) {
        const std::lock_guard lock(progress_mutex);
        if (!progress({"render", {}, static_cast<std::size_t>(done), static_cast<std::size_t>(params.height)})) cancelled = true;
      }
    });
  });
  if (cancelled) throw Cancelled("render");
  return image;
}

} // namespace slf::cook
