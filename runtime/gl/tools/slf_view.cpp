// SPDX-License-Identifier: Apache-2.0
// slf-view: looks at a cooked scene in real time, the way an engine would draw it: the
// geometry of the cooked glTF, the .slf its extension references streamed onto the GPU
// (slf_runtime_gl), every surface decoded in the material shader. In a window (GLFW) with an
// orbit and fly camera, or headless (EGL, no display) to a screenshot: .pfm or .exr linear radiance
// with slf-render's camera conventions, so the two compare pixel by pixel; .png tone mapped.
//
// Exit codes (slf/tool/tool.h): 0 success, 1 invalid input (scene or asset), 2 invalid
// arguments, 3 I/O, 4 internal (no GL 4.5 context, a shader that does not build).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include "slf/core/version.h"
#include "slf/gl/headless_context.h" // epoxy before GLFW: it must come before any GL header
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include "slf/cook/render/image_compare.h"
#include "slf/gl/program.h"
#include "slf/tool/tool.h"
#include "slf/view/orbit_camera.h"
#include "slf/view/scene_renderer.h"

namespace {

using namespace slf;
using tools::ExitCode;
constexpr const char* kTool = "slf-view";

struct Options {
  std::string scene, screenshot, size = "1280x720", look_from, look_at, method, texel = "bilinear", view = "radiance";
  std::string lod_text = "auto", compare;
  int supersample = 1;
  int camera = -1, lod = -1, width = 1280, height = 720; // lod -1: chosen per object by screen size
  float fov = 45.0f, exposure = 0.0f, lod_bias = 0.0f;
  bool no_slf = false;
};

int debug_view_of(const std::string& v) {
  if (v == "cluster") return SLF_VIEW_CLUSTER;
  if (v == "coefficients") return SLF_VIEW_COEFFICIENTS;
  if (v == "lod") return SLF_VIEW_LOD;
  if (v == "residency") return SLF_VIEW_RESIDENCY;
  return SLF_VIEW_RADIANCE;
}

// The view: --look-from/--look-at, else glTF camera N, else the scene's first perspective
// camera, else a framing view of the bounds (slf-render's policy, import/camera.h).
cook::PinholeCamera initial_camera(const Options& o, const view::CookedScene& s, const view::SceneRenderer& r) {
  std::optional<cook::PinholeCamera> view;
  if (!o.look_from.empty()) {
    view.emplace();
    view->position = *cook::parse_point(o.look_from); // checked when the arguments were parsed
    view->look_at = *cook::parse_point(o.look_at);
    view->vertical_fov = o.fov * std::numbers::pi_v<float> / 180.0f;
  }
  return cook::choose_camera(s.scene, view, o.camera >= 0 ? std::optional<int>(o.camera) : std::nullopt, r.bounds_lo(),
                             r.bounds_hi());
}

// One method's view of the scene, N x N supersampled and box-filtered when o.supersample > 1
// (the pixel integral slf-render estimates). Warnings name objects that draw their glTF
// material; `report` gets the LOD levels drawn and the GPU bytes.
struct Shot {
  cook::RgbImage image;
  std::string report;
};

gl::GlResult<Shot> render_shot(const Options& o, const view::CookedScene& scene, const cook::PinholeCamera& camera,
                               gl::MaterialLibrary& materials) {
  auto renderer = view::SceneRenderer::create(scene);
  if (!renderer) return gl::GlResult<Shot>::failure(renderer.error());
  gl::AssetStreamer stream(scene.slf);
  stream.finish();
  if (stream.asset_error()) tools::warn(kTool, fmt::format("{}: every object draws its glTF material", *stream.asset_error()));
  for (const gl::ObjectStreamStats& s : stream.stats().objects)
    if (!s.error.empty()) tools::warn(kTool, fmt::format("{}: draws its glTF material", s.error));
  auto target = view::RenderTarget::create(o.width * o.supersample, o.height * o.supersample);
  if (!target) return gl::GlResult<Shot>::failure(target.error());
  view::DrawOptions draw;
  if (o.lod >= 0) draw.lod_level = o.lod;
  draw.lod_bias = o.lod_bias - std::log2(static_cast<float>(o.supersample)); // LOD by the final pixels
  draw.texel_mode = o.texel == "bilinear" ? SLF_TEXEL_BILINEAR : SLF_TEXEL_NEAREST;
  draw.debug_view = debug_view_of(o.view);
  draw.slf = !o.no_slf;
  if (auto drawn = renderer.value().draw(target.value(), camera, stream, materials, draw); !drawn)
    return gl::GlResult<Shot>::failure(drawn.error());
  Shot shot;
  shot.image = cook::box_filter(target.value().read(), o.supersample);
  std::string lods; // the level each object drew at
  for (int l : renderer.value().drawn_lods()) lods += (lods.empty() ? "" : " ") + (l < 0 ? std::string("-") : std::to_string(l));
  std::uint64_t asset_bytes = 0;
  for (std::uint32_t i = 0; i < stream.object_count(); ++i)
    if (const gl::GpuObject* g = stream.object(i)) asset_bytes += g->asset_bytes();
  shot.report = fmt::format("{}, LOD {} [per object: {}], {:.1f} KiB on the GPU for {:.1f} KiB of asset planes", method_name(scene.method),
                            o.lod < 0 ? std::string("auto") : std::to_string(o.lod), lods,
                            static_cast<double>(stream.stats().resident) / 1024.0, static_cast<double>(asset_bytes) / 1024.0);
  return shot;
}

int screenshot(const Options& o, view::CookedScene& scene) {
  auto context = gl::HeadlessContext::create();
  if (!context) return tools::fail(kTool, ExitCode::internal, fmt::format("no headless OpenGL 4.5 context: {}", context.error()));
  if (auto check = gl::check_context(); !check) return tools::fail(kTool, ExitCode::internal, check.error());
  cook::PinholeCamera camera;
  try {
    auto renderer = view::SceneRenderer::create(scene); // for the framing camera's bounds
    if (!renderer) return tools::fail(kTool, ExitCode::invalid_input, renderer.error());
    camera = initial_camera(o, scene, renderer.value());
  } catch (const std::invalid_argument& e) {
    return tools::fail(kTool, ExitCode::invalid_arguments, fmt::format("--camera: {}", e.what()));
  }
  gl::MaterialLibrary materials;
  cook::RgbImage image;
  std::string wrote; // said only once the file is written
  if (o.compare.empty()) {
    auto shot = render_shot(o, scene, camera, materials);
    if (!shot) return tools::fail(kTool, ExitCode::internal, shot.error());
    image = std::move(shot.value().image);
    wrote = fmt::format("{}x{}, {}", o.width, o.height, shot.value().report);
  } else {
    // The path-traced reference, then every method beside the scene, on one strip.
    std::vector<cook::RgbImage> tiles;
    try {
      tiles.push_back(cook::read_pfm(o.compare));
    } catch (const std::exception& e) {
      return tools::fail(kTool, ExitCode::invalid_input, e.what());
    }
    if (tiles[0].width != o.width || tiles[0].height != o.height)
      return tools::fail(kTool, ExitCode::invalid_arguments,
                         fmt::format("{}: {}x{}, but --size is {}x{}", o.compare, tiles[0].width, tiles[0].height, o.width, o.height));
    std::string order = "reference";
    for (Method m : scene.methods) {
      auto cooked = view::load_cooked_scene(scene.gltf, m);
      if (!cooked) return tools::fail(kTool, ExitCode::invalid_input, cooked.error());
      auto shot = render_shot(o, cooked.value(), camera, materials);
      if (!shot) return tools::fail(kTool, ExitCode::internal, shot.error());
      fmt::print(stderr, "{:>5}: image PSNR {:.2f} dB against {} ({})\n", method_name(m), cook::image_psnr(shot.value().image, tiles[0]),
                 o.compare, shot.value().report);
      tiles.push_back(std::move(shot.value().image));
      order += fmt::format(", {}", method_name(m));
    }
    image = cook::side_by_side(tiles);
    wrote = fmt::format("left to right: {}", order);
  }
  try {
    cook::write_image(o.screenshot, image, cook::image_format_for(o.screenshot), o.exposure);
  } catch (const std::runtime_error& e) {
    return tools::fail(kTool, ExitCode::io, e.what());
  }
  fmt::print(stderr, "wrote {} ({})\n", o.screenshot, wrote);
  return 0;
}

// ---- the window ------------------------------------------------------------------------------

using Orbit = view::OrbitCamera;

struct WindowState {
  Orbit orbit;
  double mouse_x = 0, mouse_y = 0;
  bool dragging = false;
  int method_index = 0, lod = -1, view = SLF_VIEW_RADIANCE, texel = SLF_TEXEL_BILINEAR, camera = -1;
  bool reload = false, camera_pending = false;
};

int window(const Options& o, view::CookedScene& scene) {
  if (!glfwInit()) return tools::fail(kTool, ExitCode::internal, "GLFW cannot initialise (no display? use --screenshot)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  GLFWwindow* win = glfwCreateWindow(o.width, o.height, "slf-view", nullptr, nullptr);
  if (win == nullptr) {
    glfwTerminate();
    return tools::fail(kTool, ExitCode::internal, "no OpenGL 4.5 core window");
  }
  glfwMakeContextCurrent(win);
  glfwSwapInterval(0);
  if (auto check = gl::check_context(); !check) return tools::fail(kTool, ExitCode::internal, check.error());
  auto renderer = view::SceneRenderer::create(scene);
  if (!renderer) return tools::fail(kTool, ExitCode::invalid_input, renderer.error());
  WindowState st;
  try {
    st.orbit = Orbit::from(initial_camera(o, scene, renderer.value()));
  } catch (const std::invalid_argument& e) {
    glfwDestroyWindow(win);
    glfwTerminate();
    return tools::fail(kTool, ExitCode::invalid_arguments, fmt::format("--camera: {}", e.what()));
  }
  st.lod = o.lod;
  for (std::size_t i = 0; i < scene.methods.size(); ++i)
    if (scene.methods[i] == scene.method) st.method_index = static_cast<int>(i);
  glfwSetWindowUserPointer(win, &st);
  glfwSetKeyCallback(win, [](GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    auto& s = *static_cast<WindowState*>(glfwGetWindowUserPointer(w));
    if (key == GLFW_KEY_M) { ++s.method_index; s.reload = true; }
    if (key == GLFW_KEY_L) s.lod = s.lod >= 5 ? -1 : s.lod + 1; // auto, 0 .. 5, auto
    if (key == GLFW_KEY_V) s.view = (s.view + 1) % 5;
    if (key == GLFW_KEY_B) s.texel = 1 - s.texel;
    if (key == GLFW_KEY_C) { ++s.camera; s.camera_pending = true; } // the next glTF camera
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, 1);
  });
  glfwSetMouseButtonCallback(win, [](GLFWwindow* w, int button, int action, int) {
    auto& s = *static_cast<WindowState*>(glfwGetWindowUserPointer(w));
    if (button == GLFW_MOUSE_BUTTON_LEFT) s.dragging = action == GLFW_PRESS;
  });
  glfwSetCursorPosCallback(win, [](GLFWwindow* w, double x, double y) {
    auto& s = *static_cast<WindowState*>(glfwGetWindowUserPointer(w));
    if (s.dragging) {
      s.orbit.yaw -= static_cast<float>(x - s.mouse_x) * 0.005f;
      s.orbit.pitch = std::clamp(s.orbit.pitch + static_cast<float>(y - s.mouse_y) * 0.005f, -1.5f, 1.5f);
    }
    s.mouse_x = x;
    s.mouse_y = y;
  });
  glfwSetScrollCallback(win, [](GLFWwindow* w, double, double dy) {
    auto& s = *static_cast<WindowState*>(glfwGetWindowUserPointer(w));
    s.orbit.distance *= std::pow(0.9f, static_cast<float>(dy));
  });
  auto stream = std::make_unique<gl::AssetStreamer>(scene.slf);
  gl::MaterialLibrary materials;
  std::optional<view::RenderTarget> target;
  GLuint query = 0;
  glCreateQueries(GL_TIME_ELAPSED, 1, &query);
  double gpu_ms = 0.0, frame_ms = 0.0;
  auto last = std::chrono::steady_clock::now();
  while (!glfwWindowShouldClose(win)) {
    glfwPollEvents();
    const auto now = std::chrono::steady_clock::now();
    const float dt = std::min(std::chrono::duration<float>(now - last).count(), 0.1f);
    frame_ms = 0.9 * frame_ms + 0.1 * (1e3 * static_cast<double>(dt));
    last = now;
    {
      // Fly: W/S forward and back, A/D sideways, Q/E down and up; the orbit's centre moves with
      // the camera, at the orbit distance per second (shift: 4x).
      const cook::PinholeCamera c = st.orbit.camera();
      const glm::vec3 forward = glm::normalize(c.look_at - c.position);
      const glm::vec3 right = glm::normalize(glm::cross(forward, c.up));
      const auto held = [&](int key) { return glfwGetKey(win, key) == GLFW_PRESS ? 1.0f : 0.0f; };
      const glm::vec3 move = forward * (held(GLFW_KEY_W) - held(GLFW_KEY_S)) + right * (held(GLFW_KEY_D) - held(GLFW_KEY_A)) +
                             c.up * (held(GLFW_KEY_E) - held(GLFW_KEY_Q));
      const float speed = std::max(st.orbit.distance, 0.1f) * (held(GLFW_KEY_LEFT_SHIFT) > 0.0f ? 4.0f : 1.0f);
      st.orbit.target += move * speed * dt;
    }
    if (st.reload && !scene.methods.empty()) {
      scene.method = scene.methods[static_cast<std::size_t>(st.method_index) % scene.methods.size()];
      const std::filesystem::path next = scene.slf_of(scene.method);
      scene.slf = next;
      stream = std::make_unique<gl::AssetStreamer>(next);
      st.reload = false;
    }
    if (st.camera_pending && !scene.scene.cameras.empty()) {
      const int c = st.camera % static_cast<int>(scene.scene.cameras.size());
      if (!scene.scene.cameras[static_cast<std::size_t>(c)].orthographic) st.orbit = Orbit::from(cook::camera_from_scene(scene.scene, c));
    }
    st.camera_pending = false;
    int w = 0, h = 0;
    glfwGetFramebufferSize(win, &w, &h);
    if (w < 1 || h < 1) continue;
    if (!target || target->width() != w || target->height() != h) {
      auto t = view::RenderTarget::create(w, h);
      if (!t) return tools::fail(kTool, ExitCode::internal, t.error());
      target = std::move(t).value();
    }
    stream->update();
    view::DrawOptions draw;
    if (st.lod >= 0) draw.lod_level = st.lod;
    draw.lod_bias = o.lod_bias;
    draw.debug_view = st.view;
    draw.texel_mode = st.texel;
    glBeginQuery(GL_TIME_ELAPSED, query);
    if (auto drawn = renderer.value().draw(*target, st.orbit.camera(), *stream, materials, draw); !drawn)
      return tools::fail(kTool, ExitCode::internal, drawn.error());
    glEndQuery(GL_TIME_ELAPSED);
    GLuint64 ns = 0;
    glGetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
    gpu_ms = 0.9 * gpu_ms + 0.1 * (static_cast<double>(ns) * 1e-6);
    auto display = materials.display();
    if (!display) return tools::fail(kTool, ExitCode::internal, display.error());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, w, h);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(display.value()->id());
    glUniform1f(display.value()->uniform("slf_exposure"), o.exposure);
    glBindTextureUnit(0, target->color());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glfwSwapBuffers(win);
    const gl::StreamStats stats = stream->stats();
    static const char* views[] = {"radiance", "cluster", "coefficients", "LOD", "residency"};
    glfwSetWindowTitle(win, fmt::format("slf-view: {} | LOD {} | {} | {} | GPU {:.2f} ms, frame {:.1f} ms | {:.0f}/{:.0f} KiB "
                                        "resident  [M]ethod [L]OD [V]iew [B]ilinear [C]amera, WASDQE fly, drag orbit",
                                        method_name(scene.method), st.lod < 0 ? std::string("auto") : std::to_string(st.lod),
                                        views[st.view],
                                        st.texel == SLF_TEXEL_BILINEAR ? "bilinear" : "nearest", gpu_ms, frame_ms,
                                        static_cast<double>(stats.resident) / 1024.0, static_cast<double>(stats.wanted) / 1024.0)
                                .c_str());
  }
  glDeleteQueries(1, &query);
  target.reset();
  stream.reset();
  glfwDestroyWindow(win);
  glfwTerminate();
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  tools::report_write_limits_as_errors(); // screenshots and side-by-side images
  CLI::App app{"slf-view: a cooked scene in real time, its surface light fields decoded on the GPU"};
  app.set_version_flag("--version", std::string("slf-view ") + std::string(slf::kVersion));
  Options o;
  app.add_option("scene", o.scene, "A cooked scene (.gltf or .glb written by slf-cook)")->required();
  app.add_option("--screenshot", o.screenshot, "Render headless (EGL) to this image and exit: .pfm/.exr linear, .png tone mapped");
  app.add_option("--size", o.size, "Image or window size WxH");
  app.add_option("--camera", o.camera, "The scene's glTF camera N")->check(CLI::NonNegativeNumber);
  app.add_option("--look-from", o.look_from, "Camera position x,y,z");
  app.add_option("--look-at", o.look_at, "Camera target x,y,z");
  app.add_option("--fov", o.fov, "Vertical field of view in degrees (with --look-from)")->check(CLI::Range(0.1f, 179.0f));
  app.add_option("--method", o.method, fmt::format("Show the asset of this method beside the scene ({})", method_names()));
  app.add_option("--lod", o.lod_text,
                 "LOD level 0..16 for every object (each level halves the coefficients decoded), or auto: per object "
                 "from its size on screen, like a mip level");
  app.add_option("--lod-bias", o.lod_bias, "With --lod auto: levels added to each object's choice (positive: coarser)")
      ->check(CLI::Range(-16.0f, 16.0f));
  app.add_option("--texel", o.texel, "Texel placement: nearest or bilinear (four decodes)")->check(CLI::IsMember({"nearest", "bilinear"}));
  app.add_option("--view", o.view, "radiance, cluster, coefficients, lod, residency")
      ->check(CLI::IsMember({"radiance", "cluster", "coefficients", "lod", "residency"}));
  app.add_option("--exposure", o.exposure, "PNG and window: scale by 2^EV before the sRGB curve");
  app.add_flag("--no-slf", o.no_slf, "Draw every object with its glTF material");
  app.add_option("--supersample", o.supersample, "Screenshots: N x N samples per pixel, box-filtered (slf-render integrates pixels)")
      ->check(CLI::Range(1, 8));
  app.add_option("--compare", o.compare,
                 "Screenshots: slf-render's .pfm of the same view; writes it and every method of the scene side by side and "
                 "prints each method's image PSNR against it");
  try {
    app.parse(argc, argv);
    if (std::sscanf(o.size.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 1 || o.height < 1 || o.width > 16384 ||
        o.height > 16384)
      throw CLI::ValidationError("--size", fmt::format("'{}' is not WxH with 1..16384 per side", o.size));
    if (o.lod_text != "auto") {
      int level = -1;
      char tail = 0;
      if (std::sscanf(o.lod_text.c_str(), "%d%c", &level, &tail) != 1 || level < 0 || level > 16)
        throw CLI::ValidationError("--lod", fmt::format("'{}' is neither auto nor a level 0..16", o.lod_text));
      o.lod = level;
    }
    if (o.look_from.empty() != o.look_at.empty()) throw CLI::ValidationError("--look-from and --look-at go together");
    if (!o.look_from.empty() && (!cook::parse_point(o.look_from) || !cook::parse_point(o.look_at)))
      throw CLI::ValidationError("--look-from/--look-at", "not x,y,z");
    if (!o.screenshot.empty()) cook::image_format_for(o.screenshot);
    if (!o.compare.empty() && o.screenshot.empty()) throw CLI::ValidationError("--compare", "needs --screenshot");
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return static_cast<int>(rc == 0 ? ExitCode::success : ExitCode::invalid_arguments);
  } catch (const std::invalid_argument& e) {
    return tools::fail(kTool, ExitCode::invalid_arguments, e.what());
  }
  std::optional<Method> method;
  if (!o.method.empty()) {
    const MethodTraits* t = find_method(o.method);
    if (t == nullptr) return tools::fail(kTool, ExitCode::invalid_arguments, fmt::format("--method: unknown method '{}' ({})", o.method, method_names()));
    method = t->method;
  }
  auto scene = view::load_cooked_scene(o.scene, method);
  if (!scene) return tools::fail(kTool, ExitCode::invalid_input, scene.error());
  return o.screenshot.empty() ? window(o, scene.value()) : screenshot(o, scene.value());
}
