// SPDX-License-Identifier: Apache-2.0
// The editor's reference view: the scene path traced by the cooker's renderer (the ground
// truth of image PSNR, as slf-render makes it) on a background thread, progressively: each
// pass renders with more paths per pixel than the last (1, 4, 16, ... up to a cap) and
// replaces the image when done. A new camera cancels the pass running and starts over.
//
// Threading: every member on one thread; the render runs on the internal one.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "slf/cook/import/camera.h"
#include "slf/cook/import/gltf_import.h"
#include "slf/cook/render/image_io.h"

namespace slf::editor {

struct ReferenceOptions {
  std::filesystem::path scene;
  cook::ImportOptions import;   // the environment the cook uses
  int width = 320, height = 240;
  int max_spp = 64;             // the last pass
  int threads = 1;              // leave the other cores to the encoder and the views
  std::uint64_t seed = 1;
};

struct ReferenceImage {
  cook::RgbImage image;
  int spp = 0;                  // 0: none yet
  std::uint64_t camera_serial = 0; // which set_camera() it is of
};

class ReferenceRenderer {
public:
  explicit ReferenceRenderer(ReferenceOptions options);
  ~ReferenceRenderer();
  ReferenceRenderer(const ReferenceRenderer&) = delete;
  ReferenceRenderer& operator=(const ReferenceRenderer&) = delete;

  // Starts over from `camera` (and `width` x `height`).
  void set_view(const cook::PinholeCamera& camera, int width, int height);
  // The latest finished pass of the current view (spp 0 before the first).
  ReferenceImage latest() const;
  bool done() const;                 // the last pass of the current view is in
  std::optional<std::string> error() const; // why it cannot render (a bad scene)
  int max_spp() const { return options_.max_spp; }

private:
  void run();

  ReferenceOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<cook::PinholeCamera> camera_;
  std::uint64_t serial_ = 0;
  ReferenceImage latest_;
  bool done_ = false, stop_ = false;
  std::optional<std::string> error_;
  std::thread thread_;
};

} // namespace slf::editor
