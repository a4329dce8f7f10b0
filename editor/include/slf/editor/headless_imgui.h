// SPDX-License-Identifier: Apache-2.0
// An ImGui context with no platform or renderer backend, for scripted runs and tests: the
// display size is set, the font atlas built (ImGui needs it to lay out text) and no .ini file
// read or written. Each frame the caller sets io.DeltaTime and calls NewFrame ... Render as usual.
#pragma once

#include <imgui.h>

namespace slf::editor {

inline ImGuiContext* create_headless_imgui(float width = 1740.0f, float height = 860.0f) {
  ImGuiContext* context = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.DisplaySize = ImVec2(width, height);
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  return context;
}

} // namespace slf::editor
