// SPDX-License-Identifier: Apache-2.0
// An engine's editor embedding slfkit's panel, as far as it goes with no window: a Session on a
// scene (the background encode of the methods the views compare) until it settles, then the
// panel type an ImGui editor would draw each frame (linking it proves the exported target is whole).
#include <chrono>
#include <cstdio>
#include <thread>

#include "slf/editor/editor_panel.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: embed_editor <scene.gltf> <work folder>\n");
    return 2;
  }
  slf::editor::SessionOptions options;
  options.scene = argv[1];
  options.work_dir = argv[2];
  options.settings.placement.resolution = 8;
  options.settings.bake.m1 = 8;
  options.settings.bake.m2 = 4;
  options.settings.bake.incident_samples = 8;
  options.settings.clusters = 4;
  options.settings.sparsity = std::array<std::uint32_t, 3>{8, 4, 4};
  options.methods = {slf::Method::cpca, slf::Method::sh};
  slf::editor::Session session(options);
  const auto start = std::chrono::steady_clock::now();
  while (!(session.tick(), session.settled())) {
    if (std::chrono::steady_clock::now() - start > std::chrono::minutes(5)) return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (const slf::editor::EncodeFailure& f : session.failures()) std::fprintf(stderr, "embed_editor: %s\n", f.message.c_str());
  if (!session.failures().empty()) return 1;
  for (slf::Method m : session.methods())
    std::printf("embed_editor: %s: %zu bytes, %.2f dB\n", std::string(slf::method_traits(m).name).c_str(), session.current(m)->bytes,
                session.current(m)->psnr_eq5_rgb);
  (void)sizeof(slf::editor::EditorPanel);
  return 0;
}
