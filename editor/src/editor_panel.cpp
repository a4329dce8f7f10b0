// SPDX-License-Identifier: Apache-2.0
#include "slf/editor/editor_panel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <imgui.h>
#include <imgui_stdlib.h>
#include <nlohmann/json.hpp>

#include "slf/cook/render/image_compare.h"
#include "slf/editor/compare_image.h"
#include "slf/gl/material.h"
#include "slf/view/cooked_scene.h"
#include "slf/view/scene_renderer.h"

namespace slf::editor {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const ImVec4 kRed(1.0f, 0.35f, 0.3f, 1.0f);

std::string source_name(int source) {
  return source == kReferenceView ? std::string("reference") : std::string(method_traits(static_cast<Method>(source)).display_name);
}

cook::RgbImage blank(int w, int h) { return {w, h, std::vector<glm::vec3>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), glm::vec3(0.0f))}; }

const cook::ObjectOverrides kNoOverrides;

} // namespace

// A method's current encoding on the GPU. The geometry is the scene's, the same for every
// method and encoding (the renderer draws each object with its GpuObject's method), so only the
// asset streams anew.
struct EditorPanel::MethodGpu {
  std::uint64_t id = 0; // the log entry on the GPU
  std::unique_ptr<gl::AssetStreamer> stream;
  std::string error;
  bool complete = false;
};

struct EditorPanel::View {
  std::optional<view::RenderTarget> target;
  cook::RgbImage image, shown;
  GLuint texture = 0, query = 0;
  int tex_w = 0, tex_h = 0;
  bool dirty = true;
  int source = kReferenceView; // what it drew
  std::uint64_t drawn_id = 0;
  bool drawn_complete = false; // every layer of its asset was resident when it drew
  int reference_spp = 0;
  double gpu_ms = 0.0;
  double image_psnr = std::numeric_limits<double>::quiet_NaN(); // against the reference it was compared with
  float heat_scale = 0.0f;                                        // the scale its heat map used
  float own_heat_scale = 0.0f;                                    // automatic_heat_scale of its image
  ~View() {
    if (texture) glDeleteTextures(1, &texture);
    if (query) glDeleteQueries(1, &query);
  }
};

EditorPanel::EditorPanel(Session& session, ReferenceOptions reference, ViewSettings views)
    : session_(session), reference_options_(std::move(reference)), materials_(std::make_unique<gl::MaterialLibrary>()) {
  set_view_settings(views);
  draft_ = session_.settings();
}

EditorPanel::~EditorPanel() = default;

void EditorPanel::set_view_settings(const ViewSettings& v) {
  const bool resized = v.width != views_.width || v.height != views_.height;
  views_ = v;
  views_.sources.resize(std::clamp<std::size_t>(views_.sources.size(), 1, kMaxViews), kReferenceView);
  while (slots_.size() < views_.sources.size()) slots_.push_back(std::make_unique<View>());
  slots_.resize(views_.sources.size());
  for (auto& s : slots_) s->dirty = true;
  std::vector<Method> methods;
  auto add = [&](int src) {
    if (src != kReferenceView && std::find(methods.begin(), methods.end(), static_cast<Method>(src)) == methods.end())
      methods.push_back(static_cast<Method>(src));
  };
  for (int s : views_.sources) add(s);
  add(views_.flip_method);
  if (methods.empty()) methods.push_back(Method::ceob);
  session_.set_methods(methods);
  if (resized && camera_set_) ++camera_serial_;
}

void EditorPanel::set_camera(const view::OrbitCamera& c) {
  orbit_ = c;
  camera_set_ = true;
  ++camera_serial_;
  for (auto& s : slots_) s->dirty = true;
}

void EditorPanel::reload(Method m, const LogEntry& entry) {
  auto g = std::make_unique<MethodGpu>();
  g->id = entry.id;
  g->stream = std::make_unique<gl::AssetStreamer>(entry.encoding.slf); // loads on its own thread
  gpu_[m] = std::move(g);
}

void EditorPanel::update() {
  last_draw_ms_ = 0.0;
  session_.tick();
  // The cooked scene's geometry: imported once, off the GL thread, from the first encoding.
  if (!scene_ && !scene_loading_.valid() && scene_error_.empty())
    for (Method m : session_.methods())
      if (const LogEntry* e = session_.current(m)) {
        scene_loading_ = std::async(std::launch::async, [gltf = e->encoding.gltf] { return view::load_cooked_scene(gltf); });
        break;
      }
  if (scene_loading_.valid() && scene_loading_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    auto loaded = scene_loading_.get();
    if (!loaded) {
      scene_error_ = loaded.error();
    } else {
      scene_ = std::make_unique<view::CookedScene>(std::move(loaded.value()));
      auto r = view::SceneRenderer::create(*scene_);
      if (!r) scene_error_ = r.error();
      else renderer_.emplace(std::move(r.value()));
    }
  }
  for (Method m : session_.methods()) {
    const LogEntry* e = session_.current(m);
    auto it = gpu_.find(m);
    if (e && (it == gpu_.end() || it->second->id != e->id)) reload(m, *e);
  }
  for (auto& [m, g] : gpu_) {
    g->stream->update();
    g->complete = g->stream->stats().complete || g->stream->asset_error().has_value();
  }
  if (!camera_set_ && renderer_) {
    orbit_ = view::OrbitCamera::from(cook::choose_camera(scene_->scene, std::nullopt, std::nullopt, renderer_->bounds_lo(), renderer_->bounds_hi()));
    camera_set_ = true;
    ++camera_serial_;
  }
  // The reference: always rendered, for the reference view, the error views and image PSNR.
  if (camera_set_ && !reference_) reference_ = std::make_unique<ReferenceRenderer>(reference_options_);
  if (reference_ && sent_serial_ != camera_serial_) {
    reference_->set_view(orbit_.camera(), views_.width, views_.height);
    sent_serial_ = camera_serial_;
    ++reference_calls_;
  }
  if (reference_) {
    ReferenceImage latest = reference_->latest();
    if (latest.camera_serial == reference_calls_ && latest.spp != reference_image_.spp) {
      reference_image_ = std::move(latest);
      for (auto& v : slots_) v->dirty = true; // the reference view, the error views and image PSNR
    }
  }
  // At most one view a frame, the one waiting longest: a frame stays one draw on a software
  // rasteriser while the encoder has the cores.
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const std::size_t i = (next_view_ + k) % slots_.size();
    View& v = *slots_[i];
    const int source = i == 0 && views_.flipped ? views_.flip_method : views_.sources[i];
    bool stale = v.dirty || v.source != source;
    if (source != kReferenceView) {
      auto it = gpu_.find(static_cast<Method>(source));
      if (it != gpu_.end() && (it->second->id != v.drawn_id || !it->second->complete || !v.drawn_complete)) stale = true;
    }
    if (stale) {
      const auto t0 = std::chrono::steady_clock::now();
      render_view(v, static_cast<int>(i));
      last_draw_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      next_view_ = i + 1;
      break;
    }
  }
}

void EditorPanel::render_view(View& v, int index) {
  const int source = index == 0 && views_.flipped ? views_.flip_method : views_.sources[static_cast<std::size_t>(index)];
  v.source = source;
  v.dirty = false;
  v.reference_spp = reference_image_.spp;
  if (source == kReferenceView) {
    v.image = reference_image_.spp > 0 ? reference_image_.image : blank(views_.width, views_.height);
    v.drawn_id = 0;
    v.gpu_ms = 0.0;
  } else {
    auto it = gpu_.find(static_cast<Method>(source));
    if (it == gpu_.end() || !renderer_) {
      v.image = blank(views_.width, views_.height);
      v.drawn_id = 0;
    } else {
      MethodGpu& g = *it->second;
      if (!v.target || v.target->width() != views_.width || v.target->height() != views_.height) {
        auto t = view::RenderTarget::create(views_.width, views_.height);
        if (!t) {
          g.error = t.error();
          return;
        }
        v.target.emplace(std::move(t.value()));
      }
      view::DrawOptions options;
      if (views_.lod >= 0) options.lod_level = views_.lod;
      if (!v.query) glCreateQueries(GL_TIME_ELAPSED, 1, &v.query);
      v.drawn_complete = g.complete; // drawn again once the last layers are in
      glBeginQuery(GL_TIME_ELAPSED, v.query);
      auto drawn = renderer_->draw(*v.target, orbit_.camera(), *g.stream, *materials_, options);
      glEndQuery(GL_TIME_ELAPSED);
      GLuint64 ns = 0;
      glGetQueryObjectui64v(v.query, GL_QUERY_RESULT, &ns); // waits: the read below needs the draw anyway
      v.gpu_ms = static_cast<double>(ns) * 1e-6;
      if (!drawn) g.error = drawn.error();
      v.image = v.target->read();
      v.drawn_id = g.id;
    }
  }
  v.image_psnr = kNaN;
  if (source != kReferenceView && v.drawn_id != 0 && reference_image_.spp > 0 && v.image.width == reference_image_.image.width &&
      v.image.height == reference_image_.image.height)
    v.image_psnr = cook::image_psnr(v.image, reference_image_.image);
  refresh_shown(v);
}

void EditorPanel::refresh_shown(View& v) {
  float exposure = views_.exposure;
  const bool have_ref = reference_image_.spp > 0 && reference_image_.image.width == v.image.width &&
                        reference_image_.image.height == v.image.height;
  if (v.source != kReferenceView && views_.error != ErrorView::off && have_ref) {
    if (views_.error == ErrorView::difference) {
      v.shown = abs_difference(v.image, reference_image_.image, views_.gain);
    } else {
      // One scale for every view (given, else the largest view's own), so colours compare;
      // a view whose new image raises it redraws the others' maps (CPU work, no GL draw).
      v.own_heat_scale = automatic_heat_scale(v.image, reference_image_.image);
      float scale = views_.heat_scale;
      if (scale <= 0.0f)
        for (const auto& o : slots_)
          if (o->source != kReferenceView) scale = std::max(scale, o->own_heat_scale);
      HeatMap h = heat_map(v.image, reference_image_.image, scale);
      v.shown = std::move(h.image);
      v.heat_scale = h.scale;
      exposure = 0.0f; // the scale's colours as they are
      if (!reshowing_)
        for (auto& o : slots_)
          if (o.get() != &v && o->source != kReferenceView && !o->image.pixels.empty() && o->heat_scale != h.scale) {
            reshowing_ = true;
            refresh_shown(*o);
            reshowing_ = false;
          }
    }
  } else {
    v.shown = v.image;
  }
  if (ImGui::GetCurrentContext() == nullptr && v.texture == 0) return; // scripted, no window: no texture needed
  const std::vector<std::uint8_t> rgba = cook::tone_map_srgb8(v.shown, exposure, 4);
  if (!v.texture || v.tex_w != v.shown.width || v.tex_h != v.shown.height) {
    if (v.texture) glDeleteTextures(1, &v.texture);
    glCreateTextures(GL_TEXTURE_2D, 1, &v.texture);
    // Plain RGBA8: the bytes are already sRGB-encoded (tone_map_srgb8, as the PNG screenshot),
    // and ImGui's OpenGL3 backend draws textures as they are into a non-sRGB framebuffer.
    glTextureStorage2D(v.texture, 1, GL_RGBA8, v.shown.width, v.shown.height);
    glTextureParameteri(v.texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(v.texture, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    v.tex_w = v.shown.width;
    v.tex_h = v.shown.height;
  }
  glTextureSubImage2D(v.texture, 0, 0, 0, v.shown.width, v.shown.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
}

bool EditorPanel::settled() const {
  if (!session_.settled()) return false;
  for (Method m : session_.methods()) {
    const LogEntry* e = session_.current(m);
    auto it = gpu_.find(m);
    if (e && (it == gpu_.end() || it->second->id != e->id || !it->second->complete)) return false;
  }
  if (!reference_ || !reference_->done() || reference_image_.spp < reference_->max_spp()) {
    if (!(reference_ && reference_->error())) return false;
  }
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const View& v = *slots_[i];
    const int source = i == 0 && views_.flipped ? views_.flip_method : views_.sources[i];
    if (v.dirty || v.source != source || v.reference_spp != reference_image_.spp) return false;
    if (source != kReferenceView) {
      auto it = gpu_.find(static_cast<Method>(source));
      if (it != gpu_.end() && (it->second->id != v.drawn_id || !v.drawn_complete)) return false;
    }
  }
  return true;
}

std::vector<ViewStats> EditorPanel::stats() const {
  std::vector<ViewStats> out;
  const std::string& current = session_.settings_fingerprint();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const View& v = *slots_[i];
    ViewStats s;
    s.source = v.source;
    s.name = source_name(v.source);
    s.gpu_ms = v.gpu_ms;
    s.reference_spp = v.reference_spp;
    s.image_psnr = kNaN;
    if (v.source == kReferenceView) {
      s.ready = v.reference_spp > 0;
      s.current = reference_ && reference_->done();
    } else if (const LogEntry* e = session_.current(static_cast<Method>(v.source))) {
      s.ready = v.drawn_id == e->id;
      s.preview = e->preview;
      s.current = e->fingerprint == current && !e->preview;
      s.log_id = e->id;
      s.bytes = e->bytes;
      s.raw_bytes = e->raw_bytes;
      s.ratio = e->ratio();
      s.psnr_eq5_y = e->psnr_eq5_y;
      s.psnr_eq5_rgb = e->psnr_eq5_rgb;
      s.encode_seconds = e->encode_seconds;
      s.cook_seconds = e->encoding.seconds;
      s.image_psnr = v.image_psnr;
    }
    out.push_back(std::move(s));
  }
  return out;
}

cook::RgbImage EditorPanel::compare_image() const {
  if (slots_.empty()) return {};
  if (views_.wipe) {
    const auto l = static_cast<std::size_t>(std::clamp(views_.wipe_left, 0, static_cast<int>(slots_.size()) - 1));
    const auto r = static_cast<std::size_t>(std::clamp(views_.wipe_right, 0, static_cast<int>(slots_.size()) - 1));
    return wipe(slots_[l]->shown, slots_[r]->shown, views_.wipe_x);
  }
  std::vector<cook::RgbImage> tiles;
  for (const auto& s : slots_) tiles.push_back(s->shown.pixels.empty() ? blank(views_.width, views_.height) : s->shown);
  return cook::side_by_side(tiles);
}

std::vector<std::string> EditorPanel::errors() const {
  std::vector<std::string> out;
  for (const EncodeFailure& f : session_.failures()) out.push_back(fmt::format("{}: {}", method_traits(f.method).display_name, f.message));
  for (const auto& [m, g] : gpu_) {
    if (!g->error.empty()) out.push_back(fmt::format("{} view: {}", method_traits(m).display_name, g->error));
    if (g->stream->asset_error()) out.push_back(fmt::format("{} view: {}", method_traits(m).display_name, *g->stream->asset_error()));
  }
  if (!scene_error_.empty()) out.push_back(scene_error_);
  if (reference_ && reference_->error()) out.push_back(*reference_->error());
  return out;
}

std::string EditorPanel::stats_json() const {
  using nlohmann::json;
  json views = json::array();
  auto number = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  for (const ViewStats& s : stats()) {
    json v = {{"source", s.source == kReferenceView ? "reference" : std::string(method_traits(static_cast<Method>(s.source)).name)},
              {"name", s.name}, {"ready", s.ready}, {"current", s.current}, {"preview", s.preview}, {"gpu_ms", s.gpu_ms}, {"reference_spp", s.reference_spp},
              {"image_psnr", number(s.image_psnr)}};
    if (s.source != kReferenceView) {
      v["log_id"] = s.log_id;
      v["bytes"] = s.bytes;
      v["raw_bytes"] = s.raw_bytes;
      v["ratio"] = s.ratio;
      v["psnr_eq5_y"] = s.psnr_eq5_y;
      v["psnr_eq5_rgb"] = s.psnr_eq5_rgb;
      v["encode_seconds"] = s.encode_seconds;
      v["cook_seconds"] = s.cook_seconds;
      if (const LogEntry* e = session_.current(static_cast<Method>(s.source))) {
        json objects = json::array();
        for (const cook::CookObjectReport& o : e->encoding.report.objects)
          for (const auto& enc : o.encodings) {
            json object = {{"name", o.name}, {"hrdfs", o.hrdfs}, {"method", std::string(method_name(enc.method))},
                           {"bytes", enc.total_bytes()}, {"raw_bytes", enc.raw_bytes}, {"psnr_eq5_y", enc.planes[0].psnr_eq5},
                           {"psnr_eq5_rgb", enc.rgb.psnr_eq5}, {"psnr_rgb", enc.rgb.psnr}, {"k_used", enc.k_used},
                           {"clusters", enc.clusters}, {"sparsity", enc.sparsity}, {"error", enc.epsilon}};
            // The target mode's outcome where one was asked (what slf-cook --report says).
            if (enc.target)
              object["target"] = {{"kind", cook::target_key(enc.target->asked.kind)}, {"value", enc.target->asked.value},
                                  {"met", enc.target->met}, {"trials", enc.target->trials.size()}};
            objects.push_back(object);
          }
        v["objects"] = objects;
      }
    }
    views.push_back(v);
  }
  // What the compare view shows, in numbers: each view's mean luminance, and the mean absolute
  // difference of every pair of views' radiance (tests check views are drawn and differ).
  json differences = json::array();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    json row = json::array();
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      const cook::RgbImage& a = slots_[i]->image;
      const cook::RgbImage& b = slots_[k]->image;
      double sum = 0.0;
      if (a.pixels.size() == b.pixels.size() && !a.pixels.empty()) {
        for (std::size_t p = 0; p < a.pixels.size(); ++p) sum += glm::dot(glm::abs(a.pixels[p] - b.pixels[p]), glm::vec3(1.0f / 3.0f));
        sum /= static_cast<double>(a.pixels.size());
      }
      row.push_back(sum);
    }
    differences.push_back(row);
    double mean = 0.0;
    for (const glm::vec3& p : slots_[i]->shown.pixels) mean += 0.2126 * p.r + 0.7152 * p.g + 0.0722 * p.b;
    if (!slots_[i]->shown.pixels.empty()) mean /= static_cast<double>(slots_[i]->shown.pixels.size());
    views[i]["mean_luminance"] = mean;
  }
  json doc = {{"views", views},
              {"view_differences", differences},
              {"settings", json::parse(session_.config_json({}))},
              {"log_entries", session_.log().size()},
              {"dropped_results", session_.dropped_results()},
              {"errors", errors()},
              {"wipe", views_.wipe},
              {"flipped", views_.flipped},
              {"camera", {{"yaw", orbit_.yaw}, {"pitch", orbit_.pitch}, {"distance", orbit_.distance}}},
              {"error_view", views_.error == ErrorView::off ? "off" : views_.error == ErrorView::difference ? "difference" : "heat_map"}};
  return doc.dump(2);
}

std::optional<ParamIssue> EditorPanel::issue_for(const char* key) const {
  if (!issue_) return std::nullopt;
  const std::string k = object_.empty() ? std::string(key) : "objects." + object_ + "." + key;
  if (issue_->key.rfind(k, 0) == 0) return issue_;
  return std::nullopt;
}

// ---- the windows -----------------------------------------------------------------------------

void EditorPanel::message(const std::string& text, bool error) {
  if (error) ImGui::TextColored(kRed, "%s", text.c_str());
  else ImGui::TextUnformatted(text.c_str());
  shown_messages_.push_back(text);
}

void EditorPanel::draw() {
  shown_messages_.clear();
  update();
  draw_controls();
  draw_views();
  draw_stats();
  draw_log();
  draw_plots();
}

std::optional<ParamIssue> EditorPanel::edit(const cook::CookSettings& draft) {
  draft_ = draft;
  issue_ = session_.validate(draft_);
  if (!issue_) {
    issue_ = session_.propose(draft_);
    draft_generation_ = session_.generation();
  }
  return issue_;
}

namespace {

// A setting as the controls show it, and its edit: the selected object's override where one is
// selected (`ov`), else the scene-wide value.
template <class T>
T shown_value(const cook::ObjectOverrides* ov, std::optional<T> cook::ObjectOverrides::*field, const T& scene) {
  return ov && (ov->*field) ? *(ov->*field) : scene;
}
template <class T>
void set_value(cook::ObjectOverrides* ov, std::optional<T> cook::ObjectOverrides::*field, T& scene, T value) {
  if (ov) ov->*field = value;
  else scene = value;
}
// An InputDouble for such a setting; true when it changed.
bool input_value(const char* label, cook::ObjectOverrides* ov, std::optional<double> cook::ObjectOverrides::*field, double& scene,
                 double step, double fast, const char* format) {
  double v = shown_value(ov, field, scene);
  if (!ImGui::InputDouble(label, &v, step, fast, format)) return false;
  set_value(ov, field, scene, v);
  return true;
}

} // namespace

bool EditorPanel::edit_draft(cook::CookSettings& draft) {
  // Values the controls edit: the object's overrides, else the scene-wide settings.
  bool changed = false;
  cook::ObjectOverrides* ov = nullptr;
  if (!object_.empty()) ov = &draft.objects[object_];
  const cook::ObjectOverrides& shown_ov = ov ? *ov : kNoOverrides;

  auto show_issue = [&](const char* key) {
    if (auto i = issue_for(key)) message(i->message, true);
  };

  int tau = static_cast<int>(shown_ov.clusters.value_or(draft.clusters));
  if (ImGui::InputInt("tau (clusters)", &tau)) {
    changed = true;
    set_value(ov, &cook::ObjectOverrides::clusters, draft.clusters, static_cast<std::size_t>(std::max(tau, 0)));
  }
  show_issue("clusters");

  const std::optional<std::uint32_t> k_now = ov && ov->exemplars ? ov->exemplars : draft.exemplars;
  bool k_default = !k_now.has_value();
  if (ImGui::Checkbox("k: the method's default", &k_default)) {
    changed = true;
    const std::optional<std::uint32_t> v = k_default ? std::nullopt : std::optional<std::uint32_t>(16);
    if (ov) ov->exemplars = v;
    else draft.exemplars = v;
  }
  if (!k_default) {
    int k = static_cast<int>(k_now.value_or(16));
    if (ImGui::InputInt("k (exemplars / atoms)", &k)) {
      changed = true;
      const auto v = static_cast<std::uint32_t>(std::max(k, 0));
      if (ov) ov->exemplars = v;
      else draft.exemplars = v;
    }
  }
  show_issue("exemplars");

  const std::array<std::uint32_t, 3> t_now =
      ov && ov->sparsity ? *ov->sparsity : draft.sparsity.value_or(cook::kDefaultSparsity);
  int t[3] = {static_cast<int>(t_now[0]), static_cast<int>(t_now[1]), static_cast<int>(t_now[2])};
  if (ImGui::InputInt3("t (Y, Cb, Cr)", t)) {
    changed = true;
    const std::array<std::uint32_t, 3> v{static_cast<std::uint32_t>(std::max(t[0], 0)), static_cast<std::uint32_t>(std::max(t[1], 0)),
                                         static_cast<std::uint32_t>(std::max(t[2], 0))};
    if (ov) ov->sparsity = v; // the scene's is optional too: set_value does not fit
    else draft.sparsity = v;
  }
  show_issue("sparsity");

  // epsilon is relative to the scene's brightest light (docs/codecs.md), so useful values can be
  // 1e-5 or less where small lights are bright: typed (1e-4 reads), shown to 4 digits.
  changed |= input_value("epsilon (CEOB error)", ov, &cook::ObjectOverrides::epsilon, draft.epsilon, 0.0, 0.0, "%.4g");
  show_issue("error");

  // The target mode: a PSNR or a byte budget, for which the cooker searches epsilon (CEOB) or t
  // (the others; t above is then the cap). The same keys slf-cook reads (target_search.h).
  // For one object: "as all objects" follows the scene's target; "off" opts the object out of
  // it with its own epsilon (cook.h: an object's own error does).
  std::optional<cook::QualityTarget>& target = ov ? ov->target : draft.target;
  const int first = ov ? 2 : 1; // index of "PSNR"
  int kind = target ? (target->kind == cook::QualityTarget::Kind::psnr ? first : first + 1)
                    : (ov && ov->epsilon && draft.target ? 1 : 0);
  const char* kinds = ov ? "as all objects\0off: this object's epsilon and t\0PSNR (RGB Eq. 5, dB)\0budget (bytes)\0"
                         : "off: epsilon and t as set\0PSNR (RGB Eq. 5, dB)\0budget (bytes)\0";
  if (ImGui::Combo("target", &kind, kinds)) {
    changed = true;
    target.reset();
    if (ov && kind == 0) ov->epsilon.reset();
    if (ov && kind == 1) ov->epsilon = draft.epsilon;
    // A starting value near what the encodings give, so the search has work to do.
    if (kind == first) target = cook::QualityTarget{cook::QualityTarget::Kind::psnr, 45.0};
    if (kind == first + 1) target = cook::QualityTarget{cook::QualityTarget::Kind::bytes, 100000.0};
  }
  if (target) {
    if (target->kind == cook::QualityTarget::Kind::psnr) {
      double value = target->value;
      if (ImGui::InputDouble("dB at least", &value, 0.5, 2.0, "%.2f")) {
        changed = true;
        target->value = value;
      }
    } else {
      std::uint64_t bytes = static_cast<std::uint64_t>(target->value);
      const std::uint64_t step = 1000, fast = 10000;
      if (ImGui::InputScalar("bytes at most", ImGuiDataType_U64, &bytes, &step, &fast)) {
        changed = true;
        target->value = static_cast<double>(bytes);
      }
    }
    ImGui::TextDisabled("searches epsilon (CEOB) or t (the others)");
  } else if (ov && !ov->epsilon && draft.target) {
    ImGui::TextDisabled("searched as all objects");
  }
  show_issue("target_psnr");
  show_issue("budget");

  changed |= input_value("training fraction (CEOB)", ov, &cook::ObjectOverrides::train_fraction, draft.train_fraction, 0.05,
                         0.1, "%.2f");
  show_issue("train_fraction");
  bool chroma = shown_value(ov, &cook::ObjectOverrides::chroma_subsample, draft.chroma_subsample);
  if (ImGui::Checkbox("chroma at half angular resolution", &chroma)) {
    changed = true;
    set_value(ov, &cook::ObjectOverrides::chroma_subsample, draft.chroma_subsample, chroma);
  }
  show_issue("chroma_subsample");
  if (ov) {
    // The object's own method: every view (and the cooked asset of every method) shows this
    // object in it, e.g. an emitter in CPCA beside glossy objects in CEOB.
    int own = ov->method ? 1 + static_cast<int>(*ov->method) : 0;
    std::string items = "as each view";
    items.push_back('\0');
    for (const Method m : {Method::ceob, Method::cpca, Method::sh, Method::ksvd}) {
      items += method_traits(m).display_name;
      items.push_back('\0');
    }
    if (ImGui::Combo("method (this object)", &own, items.c_str())) {
      changed = true;
      ov->method = own == 0 ? std::nullopt : std::optional<Method>(static_cast<Method>(own - 1));
    }
  }
  if (ov && ImGui::Button("Clear this object's overrides")) {
    draft.objects.erase(object_);
    changed = true;
  }
  // An object with no override left is no entry (the config stays minimal).
  for (auto it = draft.objects.begin(); it != draft.objects.end();) {
    const cook::ObjectOverrides& o = it->second;
    if (!o.resolution && !o.spp && !o.clusters && !o.exemplars && !o.sparsity && !o.epsilon && !o.target && !o.train_fraction &&
        !o.chroma_subsample && !o.method)
      it = draft.objects.erase(it);
    else ++it;
  }
  return changed;
}

void EditorPanel::draw_controls() {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(380, 640), ImGuiCond_FirstUseEver);
  ImGui::Begin("slfkit editor");
  ImGui::PushItemWidth(180.0f); // room for the labels, which carry the paper's names
  ImGui::TextWrapped("%s", session_.scene().string().c_str());
  ImGui::InputText("##open", &open_path_);
  ImGui::SameLine();
  if (ImGui::Button("Open") && on_open && !open_path_.empty()) on_open(open_path_);

  const WorkerProgress p = session_.progress();
  if (p.busy) {
    const float f = p.total ? static_cast<float>(p.done) / static_cast<float>(p.total) : 0.0f;
    const std::string what = fmt::format("{}{}", method_traits(p.method).display_name, p.preview ? " preview" : "");
    const std::string overlay = p.eta_seconds >= 0.0
                                    ? fmt::format("{} {}: {}/{}, {:.0f} s left", what, p.stage, p.done, p.total, p.eta_seconds)
                                    : fmt::format("{} {}", what, p.stage);
    ImGui::ProgressBar(f, ImVec2(-80, 0), overlay.c_str());
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) session_.cancel();
  } else {
    ImGui::TextUnformatted(session_.cancelled() ? "cancelled" : session_.settled() ? "up to date" : "waiting to encode");
  }
  ImGui::Separator();

  // Settings changed elsewhere (undo, redo, a log row, a script): the controls follow.
  if (draft_generation_ != session_.generation()) {
    draft_ = session_.settings();
    draft_generation_ = session_.generation();
    issue_.reset();
  }
  const char* preview = object_.empty() ? "All objects" : object_.c_str();
  if (ImGui::BeginCombo("object", preview)) {
    if (ImGui::Selectable("All objects", object_.empty())) object_.clear();
    for (const SceneObjectInfo& o : session_.objects())
      if (ImGui::Selectable(fmt::format("{} ({} HRDFs)", o.name, o.hrdfs).c_str(), object_ == o.name)) object_ = o.name;
    ImGui::EndCombo();
  }
  cook::CookSettings d = draft_;
  if (edit_draft(d)) edit(d);
  if (issue_ && !issue_for("clusters") && !issue_for("exemplars") && !issue_for("sparsity") && !issue_for("error") &&
      !issue_for("train_fraction") && !issue_for("target_psnr") && !issue_for("budget"))
    message(fmt::format("{}: {}", issue_->key, issue_->message), true);

  ImGui::BeginDisabled(!session_.can_undo());
  if (ImGui::Button("Undo")) session_.undo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!session_.can_redo());
  if (ImGui::Button("Redo")) session_.redo();
  ImGui::EndDisabled();
  const ImGuiIO& io = ImGui::GetIO();
  if (io.KeyCtrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Z))) io.KeyShift ? session_.redo() : session_.undo();
  if (io.KeyCtrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Y))) session_.redo();

  ImGui::Separator();
  ImGui::TextUnformatted("Views");
  const char* sources[] = {"reference", "CEOB", "CPCA", "SH", "K-SVD"};
  ViewSettings v = views_;
  int count = static_cast<int>(v.sources.size());
  bool changed = ImGui::SliderInt("views", &count, 1, kMaxViews);
  v.sources.resize(static_cast<std::size_t>(count), kReferenceView);
  for (int i = 0; i < count; ++i) {
    int item = v.sources[static_cast<std::size_t>(i)] + 1;
    if (ImGui::Combo(fmt::format("view {}", i + 1).c_str(), &item, sources, 5)) {
      v.sources[static_cast<std::size_t>(i)] = item - 1;
      changed = true;
    }
  }
  int lod = v.lod;
  if (ImGui::SliderInt("LOD (-1: by size)", &lod, -1, 8)) {
    v.lod = lod;
    changed = true;
  }
  int error = static_cast<int>(v.error);
  changed |= ImGui::RadioButton("radiance", &error, 0);
  ImGui::SameLine();
  changed |= ImGui::RadioButton("|difference|", &error, 1);
  ImGui::SameLine();
  changed |= ImGui::RadioButton("heat map", &error, 2);
  v.error = static_cast<ErrorView>(error);
  if (v.error == ErrorView::difference) changed |= ImGui::SliderFloat("gain", &v.gain, 1.0f, 100.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
  if (v.error == ErrorView::heat_map) changed |= ImGui::InputFloat("scale (0: automatic)", &v.heat_scale);
  changed |= ImGui::SliderFloat("exposure", &v.exposure, -6.0f, 6.0f);
  changed |= ImGui::Checkbox("wipe", &v.wipe);
  if (v.wipe) {
    changed |= ImGui::SliderInt("left view", &v.wipe_left, 0, count - 1);
    changed |= ImGui::SliderInt("right view", &v.wipe_right, 0, count - 1);
    changed |= ImGui::SliderFloat("split", &v.wipe_x, 0.0f, 1.0f);
  }
  int flip = v.flip_method;
  if (ImGui::Combo("F flips view 1 to", &flip, sources + 1, 4)) {
    v.flip_method = flip;
    changed = true;
  }
  // GLFW key codes of letters are their ASCII capitals. No key repeat: holding F flips once.
  if (!io.WantTextInput && ImGui::IsKeyPressed('F', false)) {
    v.flipped = !v.flipped;
    changed = true;
  }
  if (changed) set_view_settings(v);

  ImGui::Separator();
  ImGui::InputText("config", &config_path_);
  ImGui::SameLine();
  if (ImGui::Button("Save")) {
    try {
      session_.save_config(config_path_);
      save_message_ = "saved " + config_path_ + " (slf-cook --config reads it)";
    } catch (const std::exception& e) {
      save_message_ = e.what();
    }
  }
  ImGui::InputText("output", &cook_output_);
  ImGui::SameLine();
  const CookJobStatus cj = cook_job_.status();
  if (!cj.running && ImGui::Button("Cook")) {
    cook::CookSettings s = session_.settings();
    s.output_dir = cook_output_;
    cook_job_.start(std::move(s));
  }
  if (cj.running) {
    ImGui::ProgressBar(cj.total ? static_cast<float>(cj.done) / static_cast<float>(cj.total) : 0.0f, ImVec2(-80, 0), cj.stage.c_str());
    ImGui::SameLine();
    if (ImGui::Button("Stop")) cook_job_.cancel();
  } else if (cj.message) {
    ImGui::TextWrapped("%s", cj.message->c_str());
  }
  if (!save_message_.empty()) ImGui::TextWrapped("%s", save_message_.c_str());
  for (const std::string& e : errors()) message(e, true);
  ImGui::PopItemWidth();
  ImGui::End();
}

void EditorPanel::draw_views() {
  ImGui::SetNextWindowPos(ImVec2(396, 8), ImGuiCond_FirstUseEver);
  ImGui::Begin("Views", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  const ImGuiIO& io = ImGui::GetIO();
  const std::vector<ViewStats> st = stats();
  auto caption = [&](std::size_t i) {
    const ViewStats& s = st[i];
    if (s.source == kReferenceView) return fmt::format("reference, {} spp", s.reference_spp);
    std::string c = fmt::format("{}: {:.1f} KiB, {:.1f}:1, {:.2f} dB", s.name, static_cast<double>(s.bytes) / 1024.0, s.ratio, s.psnr_eq5_rgb);
    if (std::isfinite(s.image_psnr)) c += fmt::format(", image {:.2f} dB", s.image_psnr);
    if (s.preview) c += " (preview: training...)";
    else if (!s.current) c += " (encoding...)";
    return c;
  };
  bool hovered = false;
  const ImVec2 size(static_cast<float>(views_.width), static_cast<float>(views_.height));
  if (views_.wipe) {
    // The wipe draws both views, split where the slider says.
    const auto l = static_cast<std::size_t>(std::clamp(views_.wipe_left, 0, static_cast<int>(slots_.size()) - 1));
    const auto r = static_cast<std::size_t>(std::clamp(views_.wipe_right, 0, static_cast<int>(slots_.size()) - 1));
    const ImVec2 at = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("wipe", size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
    hovered = ImGui::IsItemHovered();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float x = views_.wipe_x;
    dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(slots_[l]->texture)), at, ImVec2(at.x + size.x * x, at.y + size.y),
                 ImVec2(0, 0), ImVec2(x, 1));
    dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(slots_[r]->texture)), ImVec2(at.x + size.x * x, at.y),
                 ImVec2(at.x + size.x, at.y + size.y), ImVec2(x, 0), ImVec2(1, 1));
    dl->AddLine(ImVec2(at.x + size.x * x, at.y), ImVec2(at.x + size.x * x, at.y + size.y), IM_COL32_WHITE);
    ImGui::TextUnformatted(fmt::format("{} | {}", caption(l), caption(r)).c_str());
  } else {
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      ImGui::BeginGroup();
      // An invisible button under the image takes the drag, so it orbits the camera instead of
      // moving the window (ImGui drags a window by any empty part of it).
      const ImVec2 at = ImGui::GetCursorScreenPos();
      ImGui::InvisibleButton(fmt::format("view{}", i).c_str(), size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
      hovered |= ImGui::IsItemHovered();
      ImGui::GetWindowDrawList()->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(slots_[i]->texture)), at,
                                           ImVec2(at.x + size.x, at.y + size.y));
      ImGui::TextUnformatted(caption(i).c_str());
      ImGui::EndGroup();
      if (i % 2 == 0 && i + 1 < slots_.size()) ImGui::SameLine();
    }
  }
  if (views_.error == ErrorView::heat_map) {
    // The heat map's scale: its colours from 0 to the error at the top.
    float scale = views_.heat_scale;
    if (scale <= 0.0f)
      for (const auto& s : slots_)
        if (s->source != kReferenceView) scale = std::max(scale, s->heat_scale);  // all equal: one scale
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 at = ImGui::GetCursorScreenPos();
    for (int i = 0; i < 64; ++i) {
      const glm::vec3 c = heat_colour(static_cast<float>(i) / 63.0f);
      auto enc = [](float x) { return static_cast<int>(std::lround(255.0f * std::pow(std::clamp(x, 0.0f, 1.0f), 1.0f / 2.2f))); };
      dl->AddRectFilled(ImVec2(at.x + 3.0f * static_cast<float>(i), at.y), ImVec2(at.x + 3.0f * static_cast<float>(i + 1), at.y + 12.0f),
                        IM_COL32(enc(c.r), enc(c.g), enc(c.b), 255));
    }
    ImGui::Dummy(ImVec2(192, 12));
    ImGui::SameLine();
    message(fmt::format("0 .. {:.4g} (luminance error)", scale), false);
  }
  // One camera for every view: drag to orbit, wheel to zoom, right-drag to pan.
  if (hovered || dragging_) {
    if (ImGui::IsMouseDown(0) || ImGui::IsMouseDown(1)) dragging_ = dragging_ || hovered;
    else dragging_ = false;
    view::OrbitCamera c = orbit_;
    bool moved = false;
    if (dragging_ && ImGui::IsMouseDown(0) && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
      c.yaw -= io.MouseDelta.x * 0.005f;
      c.pitch = std::clamp(c.pitch + io.MouseDelta.y * 0.005f, -1.5f, 1.5f);
      moved = true;
    }
    if (dragging_ && ImGui::IsMouseDown(1) && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
      const cook::PinholeCamera pc = c.camera();
      const glm::vec3 f = glm::normalize(pc.look_at - pc.position);
      const glm::vec3 right = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
      const glm::vec3 up = glm::cross(right, f);
      const float s = c.distance * 0.002f;
      c.target += (-io.MouseDelta.x * s) * right + (io.MouseDelta.y * s) * up;
      moved = true;
    }
    if (hovered && io.MouseWheel != 0.0f) {
      c.distance *= std::pow(0.9f, io.MouseWheel);
      moved = true;
    }
    if (moved) set_camera(c);
  }
  ImGui::End();
}

void EditorPanel::draw_stats() {
  // Below the views (two rows of them, with captions).
  ImGui::SetNextWindowPos(ImVec2(396, 8.0f + 2.0f * (static_cast<float>(views_.height) + 48.0f) + 24.0f), ImGuiCond_FirstUseEver);
  ImGui::Begin("Statistics", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  if (ImGui::BeginTable("stats", 9, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg)) {
    for (const char* h : {"view", "bytes", "ratio", "Eq.5 Y", "Eq.5 RGB", "image PSNR", "encode s", "cook s", "GPU ms"})
      ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (const ViewStats& s : stats()) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(s.name.c_str());
      if (s.source == kReferenceView) {
        ImGui::TableNextColumn();
        ImGui::Text("%d spp", s.reference_spp);
        for (int i = 0; i < 7; ++i) ImGui::TableNextColumn();
        continue;
      }
      ImGui::TableNextColumn();
      ImGui::Text("%zu", s.bytes);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f:1", s.ratio);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f dB", s.psnr_eq5_y);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f dB", s.psnr_eq5_rgb);
      ImGui::TableNextColumn();
      if (std::isfinite(s.image_psnr)) ImGui::Text("%.2f dB", s.image_psnr);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", s.encode_seconds);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", s.cook_seconds);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", s.gpu_ms);
    }
    ImGui::EndTable();
  }
  // The target mode: what each search chose for each object, and whether it met the target.
  bool header = false;
  for (const Method m : session_.methods()) {
    const LogEntry* e = session_.current(m);
    if (!e) continue;
    for (const cook::CookObjectReport& o : e->encoding.report.objects) {
      if (o.encodings.empty() || !o.encodings[0].target) continue;
      const auto& enc = o.encodings[0];
      const auto& t = *enc.target;
      if (!header) {
        ImGui::Separator();
        ImGui::TextUnformatted("target");
        header = true;
      }
      const std::string asked = t.asked.kind == cook::QualityTarget::Kind::psnr ? fmt::format(">= {:.2f} dB", t.asked.value)
                                                                                : fmt::format("<= {:.0f} bytes", t.asked.value);
      const std::string chosen = enc.method == Method::ceob ? fmt::format("epsilon {:.3g}", enc.epsilon)
                                                   : fmt::format("t {}/{}/{}", enc.sparsity[0], enc.sparsity[1], enc.sparsity[2]);
      const std::string line = fmt::format("{} {} {}: {}, {:.2f} dB, {} bytes, {} trials{}", method_traits(enc.method).display_name, o.name,
                                           asked, chosen, enc.rgb.psnr_eq5, enc.total_bytes(), t.trials.size(),
                                           t.met ? "" : " - not met");
      message(line, !t.met);
    }
  }
  ImGui::End();
}

void EditorPanel::draw_log() {
  // Right of the views (two columns of them).
  const float right = 396.0f + 2.0f * static_cast<float>(views_.width) + 64.0f;
  ImGui::SetNextWindowPos(ImVec2(right, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(560, 400), ImGuiCond_FirstUseEver);
  ImGui::Begin("Experiment log");
  const std::vector<LogEntry>& log = session_.log();
  std::vector<const LogEntry*> rows;
  for (const LogEntry& e : log) rows.push_back(&e);
  constexpr ImGuiTableFlags flags = ImGuiTableFlags_Sortable | ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY;
  if (ImGui::BeginTable("log", 10, flags)) {
    for (const char* h : {"#", "method", "tau", "k", "t", "epsilon", "bytes", "ratio", "Eq.5 RGB", "encode s"}) ImGui::TableSetupColumn(h);
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableHeadersRow();
    if (ImGuiTableSortSpecs* sort = ImGui::TableGetSortSpecs(); sort && sort->SpecsCount > 0) {
      log_sort_column_ = sort->Specs[0].ColumnIndex;
      log_sort_ascending_ = sort->Specs[0].SortDirection == ImGuiSortDirection_Ascending;
    }
    auto key = [&](const LogEntry& e) -> double {
      const cook::CookSettings& s = e.encoding.settings;
      switch (log_sort_column_) {
      case 1: return static_cast<double>(e.encoding.method);
      case 2: return static_cast<double>(s.clusters);
      case 3: return s.exemplars ? static_cast<double>(*s.exemplars) : 0.0;
      case 4: return static_cast<double>(s.sparsity.value_or(cook::kDefaultSparsity)[0]);
      case 5: return s.epsilon;
      case 6: return static_cast<double>(e.bytes);
      case 7: return e.ratio();
      case 8: return e.psnr_eq5_rgb;
      case 9: return e.encode_seconds;
      default: return static_cast<double>(e.id);
      }
    };
    std::stable_sort(rows.begin(), rows.end(), [&](const LogEntry* a, const LogEntry* b) {
      return log_sort_ascending_ ? key(*a) < key(*b) : key(*a) > key(*b);
    });
    for (const LogEntry* e : rows) {
      const cook::CookSettings& s = e->encoding.settings;
      const auto t = s.sparsity.value_or(cook::kDefaultSparsity);
      const bool shown = session_.current(e->encoding.method) == e;
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      if (ImGui::Selectable(fmt::format("{}", e->id).c_str(), shown, ImGuiSelectableFlags_SpanAllColumns)) session_.restore(e->id);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(std::string(method_traits(e->encoding.method).display_name).c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%zu%s", s.clusters, s.objects.empty() ? "" : "*");
      ImGui::TableNextColumn();
      if (s.exemplars) ImGui::Text("%u", *s.exemplars);
      else ImGui::TextUnformatted("default");
      ImGui::TableNextColumn();
      ImGui::Text("%u/%u/%u", t[0], t[1], t[2]);
      ImGui::TableNextColumn();
      ImGui::Text("%.3g", s.epsilon);
      ImGui::TableNextColumn();
      ImGui::Text("%zu", e->bytes);
      ImGui::TableNextColumn();
      ImGui::Text("%.1f:1", e->ratio());
      ImGui::TableNextColumn();
      ImGui::Text("%.2f dB", e->psnr_eq5_rgb);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", e->encode_seconds);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

void EditorPanel::draw_plots() {
  ImGui::SetNextWindowPos(ImVec2(396.0f + 2.0f * static_cast<float>(views_.width) + 64.0f, 416), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(560, 290), ImGuiCond_FirstUseEver);
  ImGui::Begin("Rate-distortion");
  // Eq. 5 PSNR (RGB) of the selected object (or the mean) against coefficients (its LOD levels:
  // each halves t) and against bytes (every encoding in the log), one colour per method.
  const ImU32 colours[kMethodCount] = {IM_COL32(255, 120, 60, 255), IM_COL32(80, 170, 255, 255), IM_COL32(120, 220, 120, 255),
                                       IM_COL32(220, 120, 220, 255)};
  struct Point {
    double x, y;
    int method;
    bool current;
  };
  auto object_psnr = [&](const LogEntry& e, auto&& pick) -> std::optional<double> {
    double sum = 0.0;
    int n = 0;
    for (const cook::CookObjectReport& o : e.encoding.report.objects)
      if (object_.empty() || o.name == object_)
        for (const auto& enc : o.encodings) {
          sum += pick(enc);
          ++n;
        }
    if (n == 0) return std::nullopt;
    return sum / n;
  };
  std::vector<Point> by_coefficients, by_bytes;
  for (const LogEntry& e : session_.log()) {
    const bool current = session_.current(e.encoding.method) == &e;
    double bytes = 0.0;
    for (const cook::CookObjectReport& o : e.encoding.report.objects)
      if (object_.empty() || o.name == object_)
        for (const auto& enc : o.encodings) bytes += static_cast<double>(enc.total_bytes());
    if (auto y = object_psnr(e, [](const auto& enc) { return enc.rgb.psnr_eq5; }); y && std::isfinite(*y))
      by_bytes.push_back({bytes, *y, static_cast<int>(e.encoding.method), current});
    if (!current) continue;
    const std::size_t levels = e.encoding.report.objects.empty() || e.encoding.report.objects[0].encodings.empty()
                                   ? 0
                                   : e.encoding.report.objects[0].encodings[0].lod.size();
    for (std::size_t l = 0; l < levels; ++l) {
      double coefficients = 0.0;
      auto y = object_psnr(e, [&](const auto& enc) {
        coefficients = static_cast<double>(enc.lod[l].coefficients[0]);
        return enc.lod[l].rgb.psnr_eq5;
      });
      if (y && std::isfinite(*y)) by_coefficients.push_back({coefficients, *y, static_cast<int>(e.encoding.method), l == 0});
    }
  }
  auto plot = [&](const char* id, const char* x_label, const std::vector<Point>& pts, bool log_x) {
    const ImVec2 size(260, 200);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton(id, size);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRect(at, ImVec2(at.x + size.x, at.y + size.y), IM_COL32(128, 128, 128, 255));
    if (pts.empty()) return;
    auto fx = [&](double x) { return log_x ? std::log2(std::max(x, 1e-9)) : x; };
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (const Point& p : pts) {
      x0 = std::min(x0, fx(p.x)), x1 = std::max(x1, fx(p.x)), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
    if (x1 - x0 < 1e-9) x0 -= 1.0, x1 += 1.0;
    if (y1 - y0 < 1e-9) y0 -= 1.0, y1 += 1.0;
    auto sx = [&](double x) { return at.x + 24.0f + static_cast<float>((fx(x) - x0) / (x1 - x0)) * (size.x - 34.0f); };
    auto sy = [&](double y) { return at.y + size.y - 18.0f - static_cast<float>((y - y0) / (y1 - y0)) * (size.y - 28.0f); };
    for (const Point& p : pts) {
      dl->AddCircleFilled(ImVec2(sx(p.x), sy(p.y)), p.current ? 5.0f : 3.0f, colours[p.method]);
      if (p.current) dl->AddCircle(ImVec2(sx(p.x), sy(p.y)), 7.0f, IM_COL32_WHITE);
    }
    dl->AddText(ImVec2(at.x + 4, at.y + 2), IM_COL32_WHITE, fmt::format("{:.1f} dB", y1).c_str());
    dl->AddText(ImVec2(at.x + 4, at.y + size.y - 16), IM_COL32_WHITE, fmt::format("{:.1f} dB   {}", y0, x_label).c_str());
  };
  ImGui::TextUnformatted(object_.empty() ? "Eq. 5 PSNR (RGB), mean over objects" : fmt::format("Eq. 5 PSNR (RGB), {}", object_).c_str());
  plot("coefficients", "coefficients (Y, log)", by_coefficients, true);
  ImGui::SameLine();
  plot("bytes", "bytes", by_bytes, false);
  for (int m = 0; m < kMethodCount; ++m) {
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(colours[m]), "%s", std::string(method_traits(static_cast<Method>(m)).display_name).c_str());
    if (m + 1 < kMethodCount) ImGui::SameLine();
  }
  ImGui::End();
}

} // namespace slf::editor
