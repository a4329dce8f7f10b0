// SPDX-License-Identifier: Apache-2.0
// slf-editor: the editor panel (slf_editor) in a GLFW window with Dear ImGui's GLFW and OpenGL3
// backends, or headless (EGL, no display) for scripted runs: --script steps through settings
// and view changes, waits after each until everything on screen is final, then saves the
// compare view (--screenshot) and the per-view statistics with the frame times (--stats).
//
// Exit codes (slf/tool/tool.h): 0 success, 1 invalid input (the scene; an encode that fails),
// 2 invalid arguments (a flag, a config or a script step), 3 I/O, 4 internal (no GL 4.5
// context), 130 cancelled.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "slf/gl/headless_context.h" // epoxy before GLFW: it must come before any GL header
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "slf/cook/cook/cook_config.h"
#include "slf/cook/write/staged_file.h"
#include "slf/core/version.h"
#include "slf/editor/compare_image.h"
#include "slf/editor/editor_panel.h"
#include "slf/editor/headless_imgui.h"
#include "slf/editor/script.h"
#include "slf/gl/program.h"
#include "slf/tool/tool.h"

namespace {

using namespace slf;
using tools::ExitCode;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kTool = "slf-editor";

struct Options {
  std::string scene, config, work, cache, views = "ceob,cpca,sh,reference", size = "320x240";
  std::string script, screenshot, stats, ui_screenshot, window_stats;
  int reference_spp = 64;
  double debounce = 0.3, timeout = 900.0, quit_after = 0.0;
};

// Where a scene's encodings live between runs: $XDG_CACHE_HOME/slfkit/editor/<stem>-<hash>.
fs::path default_work_dir(const fs::path& scene) {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  const fs::path base = xdg && *xdg ? fs::path(xdg) : home && *home ? fs::path(home) / ".cache" : fs::temp_directory_path();
  const std::string key = fs::absolute(scene).lexically_normal().string();
  return base / "slfkit" / "editor" / fmt::format("{}-{:016x}", scene.stem().string(), std::hash<std::string>{}(key));
}

std::vector<int> parse_views(const std::string& text) {
  std::vector<int> out;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t end = std::min(text.find(',', at), text.size());
    const std::string name = text.substr(at, end - at);
    if (name == "reference") out.push_back(editor::kReferenceView);
    else if (const MethodTraits* m = find_method(name)) out.push_back(static_cast<int>(m->method));
    else throw std::invalid_argument(fmt::format("--views: '{}' is not reference or one of {}", name, method_names()));
    at = end + 1;
  }
  if (out.empty() || out.size() > editor::kMaxViews) throw std::invalid_argument("--views: 1 to 4 views");
  return out;
}

struct Setup {
  editor::SessionOptions session;
  editor::ReferenceOptions reference;
  editor::ViewSettings views;
};

Setup make_setup(const Options& o, const fs::path& scene) {
  Setup s;
  s.session.scene = scene;
  s.session.work_dir = o.work.empty() ? default_work_dir(scene) : fs::path(o.work);
  cook::CookSettings settings;
  if (!o.config.empty()) cook::load_cook_config(o.config, settings);
  else if (auto saved = editor::Session::load_state(s.session.work_dir, settings)) settings = *saved;
  if (!o.cache.empty()) settings.cache_dir = o.cache;
  s.session.settings = settings;
  s.session.debounce_seconds = o.debounce;
  s.views.sources = parse_views(o.views);
  const auto size = editor::parse_view_size(o.size);
  if (!size) throw std::invalid_argument(fmt::format("--size: '{}' is not WxH with 16..4096 each", o.size));
  s.views.width = size->first;
  s.views.height = size->second;
  s.reference.scene = scene;
  if (settings.environment) s.reference.import.environment = settings.environment;
  s.reference.width = s.views.width;
  s.reference.height = s.views.height;
  s.reference.max_spp = o.reference_spp;
  return s;
}

// ---- headless, scripted ------------------------------------------------------------------------

int scripted(const Options& o) {
  auto context = gl::HeadlessContext::create();
  if (!context) return tools::fail(kTool, ExitCode::internal, fmt::format("no headless OpenGL 4.5 context: {}", context.error()));
  if (auto check = gl::check_context(); !check) return tools::fail(kTool, ExitCode::internal, check.error());
  std::vector<std::string> steps;
  Setup setup;
  try {
    if (!o.script.empty()) steps = editor::read_script(o.script);
    setup = make_setup(o, o.scene);
  } catch (const cook::CookError& e) {
    return tools::fail(kTool, static_cast<ExitCode>(e.kind()), e.what());
  } catch (const std::invalid_argument& e) {
    return tools::fail(kTool, ExitCode::invalid_arguments, e.what());
  }
  editor::create_headless_imgui();
  // The panel as a window would show it: ImGui's OpenGL3 backend draws into a framebuffer of
  // ours (it loads its GL functions itself, through libGL, which glvnd dispatches to this
  // EGL context).
  const bool draw_ui = !o.ui_screenshot.empty();
  if (draw_ui && !ImGui_ImplOpenGL3_Init("#version 450")) {
    ImGui::DestroyContext();
    return tools::fail(kTool, ExitCode::internal, "ImGui's OpenGL3 backend cannot start on the headless context");
  }
  // Every frame; those while anything was still encoding, streaming or rendering; and the
  // busy frames without their view draw (the interface's own time, which a GPU does not change).
  std::vector<double> frame_ms, busy_frame_ms, busy_ui_ms;
  int status = 0;
  nlohmann::json step_log = nlohmann::json::array();
  {
    editor::Session session(setup.session);
    editor::EditorPanel panel(session, setup.reference, setup.views);
    // One frame as a window would run it, paced at 60 Hz; its own time is what counts.
    auto frame = [&] {
      const auto t0 = Clock::now();
      ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
      if (draw_ui) ImGui_ImplOpenGL3_NewFrame();
      ImGui::NewFrame();
      const bool busy = !panel.settled();
      panel.draw();
      ImGui::Render();
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      frame_ms.push_back(ms);
      if (busy) {
        busy_frame_ms.push_back(ms);
        busy_ui_ms.push_back(ms - panel.last_view_draw_ms());
      }
      std::this_thread::sleep_until(t0 + std::chrono::microseconds(16667));
    };
    auto settle = [&](const std::string& what) -> bool {
      const auto start = Clock::now();
      // When each view first showed the current settings' encoding, from the step's start.
      // CEOB's preview (of these settings, before its trained pairs) too.
      std::map<std::string, double> on_screen, preview_on_screen, preview_psnr;
      do {
        frame();
        const double now = std::chrono::duration<double>(Clock::now() - start).count();
        for (const editor::ViewStats& v : panel.stats()) {
          if (v.source != editor::kReferenceView && v.ready && v.current && !on_screen.count(v.name)) on_screen[v.name] = now;
          if (v.ready && v.preview && !preview_on_screen.count(v.name)) {
            preview_on_screen[v.name] = now;
            preview_psnr[v.name] = v.psnr_eq5_rgb;
          }
        }
        if (tools::cancel_requested()) return false;
        if (std::chrono::duration<double>(Clock::now() - start).count() > o.timeout) {
          status = tools::fail(kTool, ExitCode::internal, fmt::format("{}: not settled after {:.0f} s (--timeout)", what, o.timeout));
          return false;
        }
      } while (!panel.settled());
      for (int i = 0; i < 2; ++i) frame(); // what settled is drawn
      const double s = std::chrono::duration<double>(Clock::now() - start).count();
      std::string line = fmt::format("{}: settled in {:.2f} s", what, s);
      nlohmann::json shown = nlohmann::json::object(), previewed = nlohmann::json::object();
      for (const editor::ViewStats& v : panel.stats())
        if (v.source != editor::kReferenceView) {
          if (preview_on_screen.count(v.name)) {
            line += fmt::format("; {} preview on screen after {:.2f} s ({:.2f} dB)", v.name, preview_on_screen[v.name], preview_psnr[v.name]);
            previewed[v.name] = preview_on_screen[v.name];
          }
          line += fmt::format("; {} on screen after {:.2f} s ({:.2f} dB, {} bytes, cook {:.2f} s)", v.name, on_screen[v.name], v.psnr_eq5_rgb,
                              v.bytes, v.cook_seconds);
          shown[v.name] = on_screen[v.name];
        }
      fmt::print(stderr, "{}\n", line);
      step_log.push_back({{"step", what}, {"seconds", s}, {"on_screen_seconds", shown}, {"preview_on_screen_seconds", previewed}});
      return true;
    };
    tools::install_cancel_handler();
    bool ok = settle("open");
    for (std::size_t i = 0; ok && i < steps.size(); ++i) {
      try {
        editor::apply_script_step(steps[i], o.script, i, session, panel);
      } catch (const cook::CookError& e) {
        status = tools::fail(kTool, static_cast<ExitCode>(e.kind()), e.what());
        ok = false;
        break;
      }
      ok = settle(fmt::format("step {}", i + 1));
    }
    if (tools::cancel_requested()) status = static_cast<int>(ExitCode::cancelled);
    const std::vector<std::string> errors = panel.errors();
    for (const std::string& e : errors) tools::warn(kTool, e);
    if (ok && status == 0 && !errors.empty()) status = static_cast<int>(ExitCode::invalid_input);
    try {
      if (ok && status == 0 && !o.screenshot.empty()) {
        const cook::RgbImage image = panel.compare_image();
        cook::write_image(o.screenshot, image, cook::image_format_for(o.screenshot), setup.views.exposure);
        fmt::print(stderr, "wrote {} ({}x{})\n", o.screenshot, image.width, image.height);
      }
      if (ok && status == 0 && draw_ui) {
        const ImVec2 size = ImGui::GetIO().DisplaySize;
        auto target = view::RenderTarget::create(static_cast<int>(size.x), static_cast<int>(size.y));
        if (!target) throw std::runtime_error(target.error());
        ImGui_ImplOpenGL3_NewFrame();
        ImGui::NewFrame();
        panel.draw();
        ImGui::Render();
        glBindFramebuffer(GL_FRAMEBUFFER, target.value().framebuffer());
        glViewport(0, 0, target.value().width(), target.value().height());
        glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        cook::RgbImage ui = target.value().read();
        // ImGui wrote display values; write_image encodes linear ones, so decode first.
        for (glm::vec3& p : ui.pixels)
          for (int c = 0; c < 3; ++c) p[c] = cook::srgb_decode(p[c]);
        cook::write_image(o.ui_screenshot, ui, cook::image_format_for(o.ui_screenshot));
        fmt::print(stderr, "wrote {} ({}x{})\n", o.ui_screenshot, ui.width, ui.height);
      }
      if (!o.stats.empty() && status != static_cast<int>(ExitCode::cancelled)) {
        nlohmann::json doc = nlohmann::json::parse(panel.stats_json());
        auto pct = [](const std::vector<double>& v) {
          const editor::Percentiles p = editor::percentiles(v);
          return nlohmann::json{{"frames", p.count}, {"p50_ms", p.p50}, {"p95_ms", p.p95}, {"p99_ms", p.p99}, {"max_ms", p.max}};
        };
        doc["frame_times"] = pct(frame_ms);
        doc["frame_times_busy"] = pct(busy_frame_ms);
        doc["frame_times_busy_without_view_draws"] = pct(busy_ui_ms);
        doc["steps"] = step_log;
        doc["generator"] = std::string(kGenerator);
        doc["ok"] = ok && status == 0;
        const std::string text = doc.dump(2) + "\n";
        cook::write_file_atomically(o.stats, std::as_bytes(std::span(text.data(), text.size())));
        fmt::print(stderr, "wrote {}\n", o.stats);
      }
    } catch (const std::runtime_error& e) {
      status = tools::fail(kTool, ExitCode::io, e.what());
    }
    session.save_state();
  }
  if (draw_ui) ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext();
  return status;
}

// ---- the window ------------------------------------------------------------------------------

int window(const Options& o) {
  if (!glfwInit()) return tools::fail(kTool, ExitCode::internal, "GLFW cannot initialise (no display? use --script for a headless run)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  GLFWwindow* win = glfwCreateWindow(1740, 860, "slf-editor", nullptr, nullptr);
  if (win == nullptr) {
    glfwTerminate();
    return tools::fail(kTool, ExitCode::internal, "no OpenGL 4.5 core window");
  }
  glfwMakeContextCurrent(win);
  glfwSwapInterval(1);
  if (auto check = gl::check_context(); !check) return tools::fail(kTool, ExitCode::internal, check.error());
  ImGui::CreateContext();
  ImGui_ImplGlfw_InitForOpenGL(win, true);
  ImGui_ImplOpenGL3_Init("#version 450");

  static std::string dropped; // GLFW's drop callback has no user pointer of ours to spare
  glfwSetDropCallback(win, [](GLFWwindow*, int count, const char** paths) {
    if (count > 0) dropped = paths[0];
  });
  std::string scene = o.scene;
  int status = 0;
  const auto opened = Clock::now();
  std::uint64_t frames = 0;
  tools::install_cancel_handler(); // Ctrl-C or SIGTERM closes the window the normal way, saving the state
  while (!glfwWindowShouldClose(win)) {
    std::optional<Setup> setup;
    std::string open_error;
    if (!scene.empty()) {
      try {
        setup = make_setup(o, scene);
      } catch (const std::exception& e) {
        open_error = e.what();
      }
    }
    std::unique_ptr<editor::Session> session;
    std::unique_ptr<editor::EditorPanel> panel;
    if (setup) {
      session = std::make_unique<editor::Session>(setup->session);
      panel = std::make_unique<editor::EditorPanel>(*session, setup->reference, setup->views);
      panel->on_open = [&](const std::string& path) { dropped = path; };
    }
    std::string open_path;
    while (!glfwWindowShouldClose(win) && dropped.empty()) {
      glfwPollEvents();
      if (tools::cancel_requested()) glfwSetWindowShouldClose(win, 1);
      if (o.quit_after > 0.0 && std::chrono::duration<double>(Clock::now() - opened).count() > o.quit_after)
        glfwSetWindowShouldClose(win, 1);
      ++frames;
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      if (panel) {
        panel->draw();
      } else {
        ImGui::Begin("slfkit editor");
        ImGui::TextUnformatted("Drop a glTF scene on the window, or type its path:");
        ImGui::InputText("scene", &open_path);
        if (ImGui::Button("Open") && !open_path.empty()) dropped = open_path;
        if (!open_error.empty()) ImGui::TextColored(ImVec4(1, 0.35f, 0.3f, 1), "%s", open_error.c_str());
        ImGui::End();
      }
      ImGui::Render();
      int w = 0, h = 0;
      glfwGetFramebufferSize(win, &w, &h);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, w, h);
      glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      glfwSwapBuffers(win);
    }
    if (session) session->save_state();
    if (panel && !o.window_stats.empty()) {
      // What the window's input did, for tests and bug reports: the statistics --stats writes,
      // with the camera and the view settings, as the window closes, and the scene's path (the one
      // given, or dropped or typed on the open screen).
      try {
        nlohmann::json doc = nlohmann::json::parse(panel->stats_json());
        doc["scene"] = setup->session.scene.string();
        const std::string text = doc.dump(2) + "\n";
        cook::write_file_atomically(o.window_stats, std::as_bytes(std::span(text.data(), text.size())));
      } catch (const std::exception& e) {
        status = tools::fail(kTool, ExitCode::io, e.what());
      }
    }
    if (!dropped.empty()) {
      scene = std::exchange(dropped, {});
    }
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(win);
  glfwTerminate();
  fmt::print(stderr, "{}: closed after {} frames\n", kTool, frames);
  return status;
}

} // namespace

int main(int argc, char** argv) {
  tools::report_write_limits_as_errors();
  Options o;
  CLI::App app{"slf-editor: tune surface light field compression live and compare CEOB, CPCA, SH and K-SVD side by side"};
  app.set_version_flag("--version", std::string(kGenerator));
  app.add_option("scene", o.scene, "Scene to tune (.gltf or .glb); in a window, also by dropping it on the window");
  app.add_option("--config", o.config, "Starting settings: a slf-cook JSON config (docs/cook.md)");
  app.add_option("--work", o.work, "Folder for the encodings and the saved state (default: $XDG_CACHE_HOME/slfkit/editor/<scene>-<hash>)");
  app.add_option("--cache", o.cache, "The RawSlf cache (default: <work>/cache; slf-cook's --cache shares its bakes)");
  app.add_option("--views", o.views, "Views, comma separated: ceob, cpca, sh, ksvd, reference (1 to 4)");
  app.add_option("--size", o.size, "Pixels per view, WxH");
  app.add_option("--reference-spp", o.reference_spp, "Paths per pixel of the reference's last pass")->check(CLI::Range(1, 1 << 16));
  app.add_option("--debounce", o.debounce, "Seconds a change waits for the next before it encodes")->check(CLI::Range(0.0, 10.0));
  app.add_option("--script", o.script, "Headless: run these steps (a JSON list; docs/editor.md)");
  app.add_option("--screenshot", o.screenshot, "Headless: save the compare view (.png tone mapped, .pfm/.exr linear)");
  app.add_option("--ui-screenshot", o.ui_screenshot, "Headless: save the whole panel as ImGui draws it (.png)");
  app.add_option("--stats", o.stats, "Headless: write the per-view statistics and frame times as JSON");
  app.add_option("--window-stats", o.window_stats, "Window: write the statistics (camera and views included) when it closes");
  app.add_option("--quit-after", o.quit_after, "Window: close after this many seconds, as if the user had (0: never)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--timeout", o.timeout, "Headless: fail a step that has not settled after this many seconds")->check(CLI::Range(1.0, 1e6));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return tools::fail(kTool, ExitCode::invalid_arguments, fmt::format("command line: {}", e.what()));
  }
  const bool headless = !o.script.empty() || !o.screenshot.empty() || !o.stats.empty() || !o.ui_screenshot.empty();
  if (headless && o.scene.empty()) return tools::fail(kTool, ExitCode::invalid_arguments, "a headless run needs a scene");
  if (!o.scene.empty() && !fs::is_regular_file(o.scene))
    return tools::fail(kTool, ExitCode::invalid_input, fmt::format("{}: no such scene file", o.scene));
  try {
    return headless ? scripted(o) : window(o);
  } catch (const std::exception& e) {
    return tools::fail(kTool, ExitCode::internal, e.what());
  }
}
