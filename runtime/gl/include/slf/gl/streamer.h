// SPDX-License-Identifier: Apache-2.0
// Streaming a cooked asset onto the GPU the way engines stream texture mips: a background
// thread reads the memory-mapped .slf, validates and decodes each object and converts it to
// the GPU layout (prepare_object); the GL thread, once per frame, creates the objects that are
// ready and uploads coefficient rank layers coarse first (layer 0 of every plane of every
// object, then layer 1, ...) under a byte budget per frame, through a persistently mapped
// staging ring (upload_ring.h). An object draws as soon as its
// base (info, dictionaries, lookup) and first layers are resident, and refines as layers
// arrive. An object that fails to load keeps its error and stays absent (its glTF material
// draws instead); the rest stream on.
//
// Threading: construct, update() and every accessor on the GL thread (update needs the
// context current); the loading thread is internal and joined by the destructor.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "slf/gl/gpu_object.h"

namespace slf::gl {

struct StreamOptions {
  std::uint64_t frame_budget = 2u << 20; // bytes uploaded per update(), as engines budget (2 MiB)
};

// Per object, like an engine's streaming stats: bytes on the GPU, bytes it will have when
// complete, and bytes prepared on the CPU but not uploaded yet.
struct ObjectStreamStats {
  std::string name;
  std::uint64_t resident = 0, wanted = 0, in_flight = 0;
  std::uint32_t resident_layers = 0, layers = 0; // plane Y
  std::string error;                            // why the object has no SLF, if it has none
};

struct StreamStats {
  std::vector<ObjectStreamStats> objects;
  std::uint64_t resident = 0, wanted = 0, in_flight = 0;
  std::uint64_t staged = 0;  // coefficient bytes that went through the staging ring so far
  std::string staging_error; // why there is no staging ring (uploads then go directly)
  bool loading_done = false; // every object prepared (or failed)
  bool complete = false;     // and every layer resident
};

class AssetStreamer {
public:
  AssetStreamer(std::filesystem::path path, StreamOptions options = {});
  ~AssetStreamer();
  AssetStreamer(const AssetStreamer&) = delete;
  AssetStreamer& operator=(const AssetStreamer&) = delete;

  // Creates ready objects and uploads layers within the frame budget; returns bytes uploaded.
  std::uint64_t update();
  // Object `index` of the asset, or nullptr while it is not on the GPU (or failed).
  const GpuObject* object(std::uint32_t index) const;
  // Why the whole asset failed (cannot be opened, invalid), if it did.
  const std::optional<std::string>& asset_error() const { return asset_error_; }
  std::uint32_t object_count() const { return static_cast<std::uint32_t>(slots_.size()); }
  StreamStats stats() const;
  // Uploads everything that is or becomes ready, ignoring the budget; returns when complete.
  void finish();

private:
  struct Slot {
    std::string name;
    std::unique_ptr<PreparedObject> prepared; // kept until every layer is uploaded
    std::optional<GpuObject> gpu;
    std::string error;
  };
  struct Ready {
    std::uint32_t index = 0;
    std::unique_ptr<PreparedObject> prepared;
    std::string name, error;
  };
  void load(); // the loading thread
  std::uint64_t upload(std::uint64_t budget, UploadRing* ring);

  std::filesystem::path path_;
  StreamOptions options_;
  std::optional<UploadRing> ring_; // made at the first budgeted update (the context is current)
  std::string ring_error_;         // why there is none: uploads then go directly
  std::vector<Slot> slots_;
  std::optional<std::string> asset_error_;
  bool loading_done_ = false;

  std::mutex mutex_; // guards the fields below, shared with the loading thread
  std::condition_variable ready_cv_;
  std::deque<Ready> ready_;
  std::optional<std::uint32_t> count_;
  std::optional<std::string> open_error_;
  bool thread_done_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

} // namespace slf::gl
