// SPDX-License-Identifier: Apache-2.0
#include "slf/gl/streamer.h"

#include <algorithm>

#include <fmt/format.h>

#include "slf/format/slf_reader.h"

namespace slf::gl {

AssetStreamer::AssetStreamer(std::filesystem::path path, StreamOptions options)
    : path_(std::move(path)), options_(options), thread_([this] { load(); }) {}

AssetStreamer::~AssetStreamer() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void AssetStreamer::load() {
  auto file = SlfFile::open(path_);
  if (!file) {
    const std::lock_guard lock(mutex_);
    open_error_ = file.error().message();
    thread_done_ = true;
    ready_cv_.notify_all();
    return;
  }
  const std::uint32_t count = file.value().header().object_count;
  {
    const std::lock_guard lock(mutex_);
    count_ = count;
  }
  for (std::uint32_t o = 0; o < count && !stop_; ++o) {
    Ready r;
    r.index = o;
    auto object = load_object(file.value(), o);
    if (!object) {
      r.error = object.error().message();
    } else {
      r.name = object.value().name;
      auto prepared = prepare_object(object.value());
      if (!prepared) r.error = fmt::format("{}: {}", path_.filename().string(), prepared.error());
      else r.prepared = std::make_unique<PreparedObject>(std::move(prepared).value());
    }
    const std::lock_guard lock(mutex_);
    ready_.push_back(std::move(r));
    ready_cv_.notify_all();
  }
  const std::lock_guard lock(mutex_);
  thread_done_ = true;
  ready_cv_.notify_all();
}

std::uint64_t AssetStreamer::upload(std::uint64_t budget, UploadRing* ring) {
  std::deque<Ready> ready;
  {
    const std::lock_guard lock(mutex_);
    if (count_ && slots_.size() != *count_) slots_.resize(*count_);
    if (open_error_) asset_error_ = open_error_;
    ready.swap(ready_);
    loading_done_ = thread_done_ && ready_.empty();
  }
  std::uint64_t spent = 0;
  for (Ready& r : ready) {
    Slot& s = slots_[r.index];
    s.name = r.name;
    if (!r.error.empty()) {
      s.error = r.error;
      continue;
    }
    auto gpu = GpuObject::create(*r.prepared, /*all_layers=*/false);
    if (!gpu) {
      s.error = fmt::format("{}: {}", path_.filename().string(), gpu.error());
      continue;
    }
    spent += gpu.value().memory().resident;
    s.gpu = std::move(gpu).value();
    s.prepared = std::move(r.prepared);
  }
  // Coarse first: the lowest missing rank of any plane of any object goes next.
  while (spent < budget) {
    Slot* best = nullptr;
    int best_plane = 0;
    std::uint32_t best_rank = UINT32_MAX;
    for (Slot& s : slots_) {
      if (!s.gpu || !s.prepared) continue;
      for (int p = 0; p < 3; ++p) {
        const std::uint32_t r = s.gpu->resident_layers(p);
        if (r < s.gpu->layers(p) && r < best_rank) {
          best = &s;
          best_plane = p;
          best_rank = r;
        }
      }
    }
    if (best == nullptr) break;
    spent += best->gpu->upload_layer(*best->prepared, best_plane, best_rank, ring);
    if (best->gpu->fully_resident()) best->prepared.reset();
  }
  return spent;
}

std::uint64_t AssetStreamer::update() {
  if (!ring_ && ring_error_.empty()) {
    // A segment holds a frame's budget, and at least one typical layer: the first layer of a
    // frame goes out even when it alone exceeds the budget.
    auto ring = UploadRing::create(std::max<std::uint64_t>(options_.frame_budget, 1u << 20));
    if (ring) ring_ = std::move(ring).value();
    else ring_error_ = ring.error();
  }
  if (ring_) ring_->begin_frame();
  const std::uint64_t spent = upload(options_.frame_budget, ring_ ? &*ring_ : nullptr);
  if (ring_) ring_->end_frame();
  return spent;
}

void AssetStreamer::finish() {
  for (;;) {
    upload(UINT64_MAX, nullptr); // all at once: directly
    {
      std::unique_lock lock(mutex_);
      if (thread_done_ && ready_.empty()) break;
      ready_cv_.wait(lock, [&] { return !ready_.empty() || thread_done_; });
    }
  }
  upload(UINT64_MAX, nullptr);
}

const GpuObject* AssetStreamer::object(std::uint32_t index) const {
  return index < slots_.size() && slots_[index].gpu ? &*slots_[index].gpu : nullptr;
}

StreamStats AssetStreamer::stats() const {
  StreamStats out;
  out.loading_done = loading_done_;
  out.staged = ring_ ? ring_->staged_bytes() : 0;
  out.staging_error = ring_error_;
  out.complete = loading_done_;
  for (const Slot& s : slots_) {
    ObjectStreamStats o;
    o.name = s.name;
    o.error = s.error;
    if (s.gpu) {
      const GpuMemory m = s.gpu->memory();
      o.resident = m.resident;
      o.wanted = m.total;
      o.in_flight = s.prepared ? m.total - m.resident : 0;
      o.resident_layers = s.gpu->resident_layers(0);
      o.layers = s.gpu->layers(0);
      out.complete = out.complete && s.gpu->fully_resident();
    } else if (s.error.empty()) {
      out.complete = false; // not prepared yet
    }
    out.resident += o.resident;
    out.wanted += o.wanted;
    out.in_flight += o.in_flight;
    out.objects.push_back(std::move(o));
  }
  if (slots_.empty()) out.complete = loading_done_ && !asset_error_ ? true : false;
  return out;
}

} // namespace slf::gl
