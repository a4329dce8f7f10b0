// SPDX-License-Identifier: Apache-2.0
#include "slf/editor/reference_renderer.h"

#include <algorithm>
#include <memory>

#include <fmt/format.h>

#include "slf/cook/common/cook_error.h"
#include "slf/cook/render/render.h"
#include "slf/cook/trace/embree_scene.h"
#include "slf/cook/trace/lights.h"
#include "slf/cook/trace/path_tracer.h"

namespace slf::editor {

ReferenceRenderer::ReferenceRenderer(ReferenceOptions options) : options_(std::move(options)) {
  thread_ = std::thread([this] { run(); });
}

ReferenceRenderer::~ReferenceRenderer() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void ReferenceRenderer::set_view(const cook::PinholeCamera& camera, int width, int height) {
  {
    std::lock_guard lock(mutex_);
    camera_ = camera;
    options_.width = width;
    options_.height = height;
    ++serial_;
    done_ = false;
  }
  wake_.notify_all();
}

ReferenceImage ReferenceRenderer::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

bool ReferenceRenderer::done() const {
  std::lock_guard lock(mutex_);
  return done_ || error_.has_value();
}

std::optional<std::string> ReferenceRenderer::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

void ReferenceRenderer::run() {
  // The scene is imported and its BVH built once; every pass reuses them.
  std::unique_ptr<cook::Scene> scene;
  std::unique_ptr<cook::EmbreeScene> embree;
  std::unique_ptr<cook::Lights> lights;
  std::unique_ptr<cook::PathTracer> tracer;
  std::uint64_t rendered = 0; // the serial whose passes are running
  int spp = 0;
  for (;;) {
    cook::PinholeCamera camera;
    cook::RenderParams params;
    std::uint64_t serial = 0;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || (camera_ && !error_ && (serial_ != rendered || spp < options_.max_spp)); });
      if (stop_) return;
      if (serial_ != rendered) {
        rendered = serial_;
        spp = 0;
      }
      serial = serial_;
      camera = *camera_;
      spp = spp == 0 ? 1 : std::min(spp * 4, options_.max_spp);
      params = {.width = options_.width, .height = options_.height, .spp = spp, .seed = options_.seed, .threads = options_.threads};
    }
    try {
      if (!tracer) {
        scene = std::make_unique<cook::Scene>(cook::import_gltf(options_.scene, options_.import));
        embree = std::make_unique<cook::EmbreeScene>(*scene);
        lights = std::make_unique<cook::Lights>(*embree);
        tracer = std::make_unique<cook::PathTracer>(*embree, *lights);
      }
      const cook::Progress progress = [&](const cook::ProgressInfo&) {
        std::lock_guard lock(mutex_);
        return !stop_ && serial_ == serial;
      };
      cook::RgbImage image = cook::render_view(*tracer, camera, params, progress);
      std::lock_guard lock(mutex_);
      if (serial_ == serial) {
        latest_ = {std::move(image), params.spp, serial};
        done_ = params.spp >= options_.max_spp;
      }
    } catch (const cook::Cancelled&) {
      // a new view: the loop starts it over
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      error_ = fmt::format("reference: {}", e.what());
    }
  }
}

} // namespace slf::editor
