// SPDX-License-Identifier: Apache-2.0
#include "slf/editor/script.h"

#include <cstdio>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "slf/cook/cook/cook_config.h"

namespace slf::editor {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxScriptBytes = 1u << 20;

[[noreturn]] void fail(const fs::path& file, const std::string& where, const std::string& what) {
  throw cook::CookError(cook::CookErrorKind::invalid_arguments, file.string(), where, what);
}

int source_of(const json& v, const fs::path& file, const std::string& where) {
  if (!v.is_string()) fail(file, where, fmt::format("must be a method name or \"reference\", not {}", v.dump()));
  const std::string name = v.get<std::string>();
  if (name == "reference") return kReferenceView;
  const MethodTraits* m = find_method(name);
  if (!m) fail(file, where, fmt::format("'{}' is not reference or one of {}", name, method_names()));
  return static_cast<int>(m->method);
}

} // namespace

std::optional<std::pair<int, int>> parse_view_size(const std::string& text) {
  int w = 0, h = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &rest) != 2) return std::nullopt;
  if (w < 16 || h < 16 || w > 4096 || h > 4096) return std::nullopt;
  return std::pair{w, h};
}

std::vector<std::string> read_script(const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw cook::CookError(cook::CookErrorKind::io, file.string(), "", "cannot read: " + ec.message());
  if (size > kMaxScriptBytes) fail(file, "", fmt::format("{} bytes, over the 1 MiB a script may have", size));
  std::ifstream in(file, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(size))) throw cook::CookError(cook::CookErrorKind::io, file.string(), "", "cannot read");
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    fail(file, "", fmt::format("invalid JSON: {}", e.what()));
  }
  if (!doc.is_array()) fail(file, "", "must be a JSON list of steps");
  std::vector<std::string> steps;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    if (!doc[i].is_object()) fail(file, fmt::format("step {}", i + 1), "must be a JSON object");
    steps.push_back(doc[i].dump());
  }
  return steps;
}

void apply_script_step(const std::string& text, const fs::path& file, std::size_t index, Session& session, EditorPanel& panel) {
  const std::string step = fmt::format("step {}", index + 1);
  json doc = json::parse(text);
  ViewSettings v = panel.view_settings();
  bool views_changed = false;
  auto take = [&](const char* key) -> std::optional<json> {
    auto it = doc.find(key);
    if (it == doc.end()) return std::nullopt;
    json value = *it;
    doc.erase(it);
    return value;
  };
  auto where = [&](const std::string& key) { return step + ": " + key; };
  auto number = [&](const json& j, const std::string& key, double lo, double hi) {
    if (!j.is_number()) fail(file, where(key), fmt::format("must be a number, not {}", j.dump()));
    const double x = j.get<double>();
    if (!(x >= lo && x <= hi)) fail(file, where(key), fmt::format("{} is out of range [{}, {}]", x, lo, hi));
    return x;
  };
  if (auto j = take("method")) fail(file, where("method"), "the views choose the methods: use \"views\"");
  if (auto j = take("views")) {
    if (!j->is_array() || j->empty() || j->size() > kMaxViews) fail(file, where("views"), fmt::format("must list 1 to {} views", kMaxViews));
    v.sources.clear();
    for (std::size_t i = 0; i < j->size(); ++i) v.sources.push_back(source_of((*j)[i], file, where(fmt::format("views[{}]", i))));
    views_changed = true;
  }
  if (auto j = take("size")) {
    const auto a = j->is_string() ? parse_view_size(j->get<std::string>()) : std::nullopt;
    if (!a) fail(file, where("size"), fmt::format("must be \"WxH\" with 16..4096 each, not {}", j->dump()));
    v.width = a->first;
    v.height = a->second;
    views_changed = true;
  }
  if (auto j = take("error_view")) {
    const std::string e = j->is_string() ? j->get<std::string>() : "";
    if (e == "off") v.error = ErrorView::off;
    else if (e == "difference") v.error = ErrorView::difference;
    else if (e == "heat_map") v.error = ErrorView::heat_map;
    else fail(file, where("error_view"), fmt::format("must be off, difference or heat_map, not {}", j->dump()));
    views_changed = true;
  }
  if (auto j = take("gain")) v.gain = static_cast<float>(number(*j, "gain", 1e-3, 1e6)), views_changed = true;
  if (auto j = take("heat_scale")) v.heat_scale = static_cast<float>(number(*j, "heat_scale", 0.0, 1e9)), views_changed = true;
  if (auto j = take("exposure")) v.exposure = static_cast<float>(number(*j, "exposure", -32.0, 32.0)), views_changed = true;
  if (auto j = take("lod")) v.lod = static_cast<int>(number(*j, "lod", -1, 16)), views_changed = true;
  if (auto j = take("flip")) {
    if (!j->is_boolean()) fail(file, where("flip"), "must be true or false");
    v.flipped = j->get<bool>();
    views_changed = true;
  }
  if (auto j = take("flip_method")) {
    const int s = source_of(*j, file, where("flip_method"));
    if (s == kReferenceView) fail(file, where("flip_method"), "must be a method");
    v.flip_method = s;
    views_changed = true;
  }
  if (auto j = take("wipe")) {
    if (j->is_boolean()) {
      v.wipe = j->get<bool>();
    } else if (j->is_object()) {
      v.wipe = true;
      const int n = static_cast<int>(v.sources.size());
      if (j->contains("left")) v.wipe_left = static_cast<int>(number((*j)["left"], "wipe.left", 0, n - 1));
      if (j->contains("right")) v.wipe_right = static_cast<int>(number((*j)["right"], "wipe.right", 0, n - 1));
      if (j->contains("x")) v.wipe_x = static_cast<float>(number((*j)["x"], "wipe.x", 0, 1));
    } else {
      fail(file, where("wipe"), "must be true, false or {\"left\": i, \"right\": j, \"x\": 0..1}");
    }
    views_changed = true;
  }
  if (views_changed) panel.set_view_settings(v);
  if (auto j = take("camera")) {
    // Relative to the current orbit: {"yaw": radians, "pitch": radians, "zoom": factor}.
    if (!j->is_object()) fail(file, where("camera"), "must be {\"yaw\": .., \"pitch\": .., \"zoom\": ..}");
    view::OrbitCamera c = panel.camera();
    if (j->contains("yaw")) c.yaw += static_cast<float>(number((*j)["yaw"], "camera.yaw", -100, 100));
    if (j->contains("pitch")) c.pitch = std::clamp(c.pitch + static_cast<float>(number((*j)["pitch"], "camera.pitch", -3, 3)), -1.5f, 1.5f);
    if (j->contains("zoom")) c.distance /= static_cast<float>(number((*j)["zoom"], "camera.zoom", 1e-3, 1e3));
    panel.set_camera(c);
  }
  if (auto j = take("undo")) for (int i = static_cast<int>(number(*j, "undo", 0, 1000)); i > 0; --i) session.undo();
  if (auto j = take("redo")) for (int i = static_cast<int>(number(*j, "redo", 0, 1000)); i > 0; --i) session.redo();
  if (auto j = take("restore")) {
    const auto id = static_cast<std::uint64_t>(number(*j, "restore", 1, 1e15));
    if (!session.restore(id)) fail(file, where("restore"), fmt::format("the log has no entry {}", id));
  }
  if (doc.empty()) return;
  // The rest are the cooker config's keys, on top of the current settings.
  cook::CookSettings s = session.settings();
  try {
    cook::apply_cook_config(doc.dump(), file, s);
  } catch (const cook::CookError& e) {
    fail(file, where(e.where()), e.what_only());
  }
  if (auto issue = session.propose(s)) fail(file, where(issue->key), issue->message);
}

} // namespace slf::editor
