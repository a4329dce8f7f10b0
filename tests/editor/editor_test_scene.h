// SPDX-License-Identifier: Apache-2.0
// The editor tests' scene: content/fig4_sphere at settings that bake and encode in well under a
// second (8x8 texels, 8x4 directions), so a test can wait for several encodes.
#pragma once

#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "slf/editor/session.h"

namespace slf::editor::testing {

inline std::filesystem::path scene_path() { return std::filesystem::path(SLF_CONTENT_DIR) / "fig4_sphere" / "fig4_alpha_0_05.gltf"; }

inline cook::CookSettings small_settings() {
  cook::CookSettings s;
  s.placement.resolution = 8;
  s.bake.m1 = 8;
  s.bake.m2 = 4;
  s.bake.incident_samples = 8;
  s.clusters = 2;
  s.sparsity = std::array<std::uint32_t, 3>{4, 2, 2};
  s.exemplars = 4;
  s.lod_levels = 2;
  s.threads = 2;
  return s;
}

// A fresh work folder per test (the encodings, the cache).
inline std::filesystem::path work_dir(const std::string& name) {
  const auto dir = std::filesystem::path(SLF_TEST_WORK_DIR) / name;
  std::filesystem::remove_all(dir);
  return dir;
}

inline SessionOptions small_session(const std::string& name, std::vector<Method> methods = {Method::cpca, Method::sh}) {
  SessionOptions o;
  o.scene = scene_path();
  o.work_dir = work_dir(name);
  o.settings = small_settings();
  o.methods = std::move(methods);
  o.debounce_seconds = 0.2;
  return o;
}

// Ticks until `done` (real time: the worker runs on its own thread); false after `limit`.
template <typename Done>
bool tick_until(Session& s, Done done, std::chrono::seconds limit = std::chrono::seconds(120)) {
  const auto start = Clock::now();
  while (Clock::now() - start < limit) {
    s.tick();
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

inline bool settle(Session& s) {
  return tick_until(s, [&] { return s.settled(); });
}

} // namespace slf::editor::testing
