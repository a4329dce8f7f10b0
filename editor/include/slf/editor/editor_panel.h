// SPDX-License-Identifier: Apache-2.0
// The editor panel: Dear ImGui windows over a Session (session.h) that tune tau, k, t and
// epsilon per object or for all, compare up to four views of the scene with one shared camera
// (each view a method's current encoding drawn by the GPU runtime, or the path-traced
// reference), show the error against the reference, a split-screen wipe, live statistics, the
// rate-distortion plots and the experiment log.
//
// Embedding (docs/editor.md): with an ImGui context and a current OpenGL 4.5 core context,
// create the panel with a session and call draw() between ImGui::NewFrame() and
// ImGui::Render() every frame. It renders its views into its own framebuffers and shows them
// as ImGui images (texture ids are GL texture names, as ImGui's OpenGL3 backend takes them);
// it never touches the default framebuffer. The GL thread only.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slf/cook/render/image_io.h"
#include "slf/editor/cook_job.h"
#include "slf/editor/reference_renderer.h"
#include "slf/editor/session.h"
#include "slf/view/cooked_scene.h"
#include "slf/view/orbit_camera.h"
#include "slf/view/scene_renderer.h"

namespace slf::gl {
class MaterialLibrary;
}

namespace slf::editor {

inline constexpr int kReferenceView = -1; // a view's source: the path-traced reference
inline constexpr int kMaxViews = 4;

enum class ErrorView { off, difference, heat_map };

struct ViewSettings {
  std::vector<int> sources{static_cast<int>(Method::ceob), static_cast<int>(Method::cpca), static_cast<int>(Method::sh),
                           kReferenceView}; // 1..4 views: a Method as int, or kReferenceView
  int width = 320, height = 240;            // pixels per view
  ErrorView error = ErrorView::off;         // for every method view, against the reference
  float gain = 8.0f;                        // difference view
  float heat_scale = 0.0f;                  // heat map: the error at the top of the scale; 0: automatic (compare_image.h), shared by the views
  bool wipe = false;                        // the compare view is view wipe_left | view wipe_right
  int wipe_left = 0, wipe_right = 1;
  float wipe_x = 0.5f;
  int flip_method = static_cast<int>(Method::cpca); // the F key shows it in view 0, in place
  bool flipped = false;
  int lod = -1;                             // LOD level every object draws at; -1: by screen size
  float exposure = 0.0f;
};

// What a view shows, measured.
struct ViewStats {
  int source = kReferenceView;
  std::string name;            // "CEOB", ..., "reference"
  bool ready = false;          // something is drawn
  bool current = false;        // of the current settings (false while an encode is pending)
  bool preview = false;        // CEOB's preview of the current settings (Session::current)
  std::uint64_t log_id = 0;
  std::size_t bytes = 0, raw_bytes = 0;
  double ratio = 0.0, psnr_eq5_y = 0.0, psnr_eq5_rgb = 0.0;
  double image_psnr = 0.0;     // against the reference image; NaN without one
  double encode_seconds = 0.0; // the cooker's cluster + encode time
  double cook_seconds = 0.0;   // the whole background cook, wall
  double gpu_ms = 0.0;         // GPU time of the view's last draw (GL_TIME_ELAPSED)
  int reference_spp = 0;       // of the reference it was compared with
};

class EditorPanel {
public:
  // `reference` names the scene and the environment for the path-traced view.
  EditorPanel(Session& session, ReferenceOptions reference, ViewSettings views = {});
  ~EditorPanel();
  EditorPanel(const EditorPanel&) = delete;
  EditorPanel& operator=(const EditorPanel&) = delete;

  // The panel's windows, for this frame (calls update() first).
  void draw();
  // Advances the session, swaps in finished encodings, streams, and re-renders the views that
  // are out of date. draw() calls it; a scripted run may call it without ImGui.
  void update();

  ViewSettings& view_settings() { return views_; }
  void set_view_settings(const ViewSettings& v); // applies sources (the session's methods), sizes
  view::OrbitCamera& camera() { return orbit_; }
  void set_camera(const view::OrbitCamera& c);
  // Everything on screen is final: the session settled, every stream complete, the reference
  // at its last pass, every view rendered since.
  bool settled() const;
  std::vector<ViewStats> stats() const;
  // The compare view as linear RGB: the views side by side (or the wipe), error views as shown.
  cook::RgbImage compare_image() const;
  // The views, the settings and the errors as JSON (slf-editor --stats).
  std::string stats_json() const;
  // What a tuning control does when its value changes: `draft` becomes the controls' values
  // and, if valid, the session's settings (undoable, encoded after the debounce); if not, the
  // message is shown next to the control and nothing is applied. Returns the message.
  std::optional<ParamIssue> edit(const cook::CookSettings& draft);
  // The message shown for a value that cannot be applied, if any (tests read it).
  const std::optional<ParamIssue>& issue() const { return issue_; }
  // Wall time of the view drawn by the last update() (draw, read back, tone map, upload; 0 when
  // none was): on a software rasteriser this is the GPU's work done by the CPU.
  double last_view_draw_ms() const { return last_draw_ms_; }
  // The messages the last draw() put on screen, in order: values that cannot be applied, errors,
  // the heat map's scale (what a user reads; tests check them).
  const std::vector<std::string>& shown_messages() const { return shown_messages_; }
  // Errors to show: failed encodes, views that cannot draw, the reference.
  std::vector<std::string> errors() const;
  // The object the tuning controls edit: empty for every object.
  std::string& selected_object() { return object_; }
  // Called when the user asks to open another scene (path field, dropped file): the app makes
  // a new session and panel.
  std::function<void(const std::string&)> on_open;

private:
  struct MethodGpu;
  struct View;
  void reload(Method m, const LogEntry& entry);
  void render_view(View& v, int index);
  void refresh_shown(View& v);
  void message(const std::string& text, bool error);
  void draw_controls();
  void draw_views();
  void draw_stats();
  void draw_log();
  void draw_plots();
  bool edit_draft(cook::CookSettings& draft); // the tuning controls; true when one changed
  std::optional<ParamIssue> issue_for(const char* key) const;

  Session& session_;
  ViewSettings views_;
  ReferenceOptions reference_options_;
  std::unique_ptr<ReferenceRenderer> reference_;
  ReferenceImage reference_image_;
  std::unique_ptr<gl::MaterialLibrary> materials_; // the context's programs, shared by every view
  std::future<gl::GlResult<view::CookedScene>> scene_loading_;
  std::unique_ptr<view::CookedScene> scene_;      // the geometry every view draws
  std::optional<view::SceneRenderer> renderer_;
  std::string scene_error_;
  std::size_t next_view_ = 0;
  double last_draw_ms_ = 0.0;
  std::vector<std::string> shown_messages_;
  std::map<Method, std::unique_ptr<MethodGpu>> gpu_;
  std::vector<std::unique_ptr<View>> slots_;
  view::OrbitCamera orbit_;
  bool camera_set_ = false;
  std::uint64_t camera_serial_ = 0;  // bumped by every camera or view size change
  std::uint64_t sent_serial_ = 0;    // the camera_serial_ the reference renders
  std::uint64_t reference_calls_ = 0; // ReferenceRenderer::set_view calls (its image's serial)
  cook::CookSettings draft_;            // the controls' values (may be invalid)
  std::uint64_t draft_generation_ = ~0ull;
  std::optional<ParamIssue> issue_;
  std::string object_;
  std::string open_path_, config_path_ = "cook.json", cook_output_ = "cooked";
  std::string save_message_;
  CookJob cook_job_;
  bool dragging_ = false;
  bool reshowing_ = false; // refresh_shown is redrawing the other views' heat maps
  int log_sort_column_ = 0;
  bool log_sort_ascending_ = true;
};

} // namespace slf::editor
