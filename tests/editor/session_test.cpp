// SPDX-License-Identifier: Apache-2.0
// The editing session with no UI: a change encodes once its debounce has passed, a result of
// stale settings is dropped and never shown, an invalid value is refused with its message and
// changes nothing, undo and redo restore the parameters (and show their encodings at once from
// the log), and a saved config makes slf-cook's library cook the same bytes.
#include "slf/editor/session.h"

#include <algorithm>
#include <fstream>
#include <atomic>
#include <future>
#include <memory>
#include <thread>
#include <iterator>

#include <gtest/gtest.h>

#include "editor/editor_test_scene.h"
#include "slf/cook/cook/cook_config.h"

namespace slf::editor {
namespace {

namespace fs = std::filesystem;
using testing::settle;
using testing::small_session;
using testing::tick_until;

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(EditorSession, OpensByEncodingEveryComparedMethod) {
  Session s(small_session("opens"));
  ASSERT_TRUE(settle(s));
  ASSERT_TRUE(s.failures().empty()) << s.failures()[0].message;
  for (Method m : {Method::cpca, Method::sh}) {
    const LogEntry* e = s.current(m);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->encoding.method, m);
    EXPECT_TRUE(fs::is_regular_file(e->encoding.slf)) << e->encoding.slf;
    EXPECT_TRUE(fs::is_regular_file(e->encoding.gltf)) << e->encoding.gltf;
    EXPECT_GT(e->bytes, 0u);
    EXPECT_GT(e->raw_bytes, e->bytes);
    EXPECT_GT(e->psnr_eq5_rgb, 10.0);
  }
  ASSERT_EQ(s.objects().size(), 2u); // the sphere and the ground
  for (const SceneObjectInfo& o : s.objects()) EXPECT_GT(o.hrdfs, 0u) << o.name;
}

// CEOB's preview: its unannealed start pairs, on screen before the trained encoding of the same
// settings, labelled as a preview, never in the log, not "settled"; the trained one replaces it.
// The trained cook is held (before_cook is not called for previews) until the preview has been
// seen, so the two cannot arrive in one batch. The preview's folder outlives its replacement
// (a view may still be reading it) and goes with the session.
TEST(EditorSession, CeobShowsItsPreviewUntilTheTrainedEncodingReplacesIt) {
  auto seen_preview = std::make_shared<std::atomic<bool>>(false);
  SessionOptions o = small_session("preview", {Method::ceob});
  o.before_cook = [seen_preview](std::uint64_t, Method) {
    const auto start = Clock::now();
    while (!*seen_preview && Clock::now() - start < std::chrono::seconds(60)) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  };
  fs::path preview_dir;
  {
    Session s(std::move(o));
    const LogEntry* seen = nullptr;
    double preview_psnr = 0.0;
    ASSERT_TRUE(tick_until(s, [&] {
      const LogEntry* e = s.current(Method::ceob);
      if (e && e->preview && !seen) {
        seen = e;
        preview_dir = e->encoding.settings.output_dir;
        preview_psnr = e->psnr_eq5_rgb;
        EXPECT_FALSE(s.settled()) << "settled on a preview";
        EXPECT_TRUE(s.log().empty()) << "a preview went into the log";
        EXPECT_NE(e->id & kPreviewId, 0u);
        EXPECT_TRUE(e->encoding.settings.ceob_preview);
        EXPECT_TRUE(fs::is_regular_file(e->encoding.slf)) << e->encoding.slf;
        EXPECT_EQ(e->fingerprint, s.settings_fingerprint());
        *seen_preview = true;
      }
      return s.settled();
    }));
    ASSERT_TRUE(s.failures().empty()) << s.failures()[0].message;
    ASSERT_NE(seen, nullptr) << "no preview was shown before the trained encoding";
    const LogEntry* trained = s.current(Method::ceob);
    ASSERT_NE(trained, nullptr);
    EXPECT_FALSE(trained->preview);
    EXPECT_FALSE(trained->encoding.settings.ceob_preview);
    ASSERT_EQ(s.log().size(), 1u);
    EXPECT_EQ(s.log()[0].id, trained->id);
    EXPECT_TRUE(fs::exists(preview_dir)) << "the replaced preview's folder went at once (a view may still read it)";
    EXPECT_GT(preview_psnr, 10.0);
    EXPECT_NE(preview_psnr, trained->psnr_eq5_rgb) << "training changed nothing: the test says nothing";
  }
  EXPECT_FALSE(fs::exists(preview_dir)) << "the preview's folder outlived the session";
}

// The generations whose CEOB preview the worker cooked: their folders stay in the work dir
// until eight later previews have been replaced (session.h), so each leaves a trace.
std::vector<std::string> preview_folders(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && e.path().filename().string().ends_with("-ceob-preview")) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// A change of the error threshold only re-encodes from CEOB's annealing in memory (faster than a
// preview), so it gets no preview; a change of tau anneals afresh and gets one.
TEST(EditorSession, OnlyChangesThatAnnealAgainGetAPreview) {
  Session s(small_session("preview-when", {Method::ceob}));
  ASSERT_TRUE(settle(s));
  ASSERT_TRUE(s.failures().empty()) << s.failures()[0].message;
  const std::vector<std::string> first = preview_folders(s.work_dir());
  ASSERT_EQ(first.size(), 1u) << "the opening encoding had no preview";
  cook::CookSettings c = s.settings();
  c.epsilon = 0.002;
  ASSERT_FALSE(s.propose(c));
  ASSERT_TRUE(settle(s));
  EXPECT_EQ(preview_folders(s.work_dir()), first) << "an error-threshold change was previewed";
  EXPECT_EQ(s.current(Method::ceob)->encoding.settings.epsilon, 0.002);
  c.objects[s.objects()[0].name].epsilon = 0.004; // one object's own threshold, as the panel sets it
  ASSERT_FALSE(s.propose(c));
  ASSERT_TRUE(settle(s));
  EXPECT_EQ(preview_folders(s.work_dir()), first) << "an object's error-threshold change was previewed";
  c.clusters = 3;
  ASSERT_FALSE(s.propose(c));
  ASSERT_TRUE(settle(s));
  EXPECT_EQ(preview_folders(s.work_dir()).size(), 2u) << "a tau change was not previewed";
}

// An encoding from the disk cache was not annealed in this process, so the annealing memo may
// not hold it: the next error-threshold change is previewed.
TEST(EditorSession, AfterACachedEncodingAnErrorChangeIsPreviewed) {
  SessionOptions o = small_session("preview-after-cache", {Method::ceob});
  {
    Session first(o);
    ASSERT_TRUE(settle(first));
  }
  Session s(o); // the same work folder: every encoding of the opening comes from its cache
  ASSERT_TRUE(settle(s));
  ASSERT_TRUE(s.failures().empty()) << s.failures()[0].message;
  const std::size_t before = preview_folders(s.work_dir()).size();
  cook::CookSettings c = s.settings();
  c.epsilon = 0.002;
  ASSERT_FALSE(s.propose(c));
  ASSERT_TRUE(settle(s));
  EXPECT_EQ(preview_folders(s.work_dir()).size(), before + 1) << "an error change after a cached encoding had no preview";
}

TEST(EditorSession, WithoutPreviewsCeobShowsOnlyTrainedEncodings) {
  SessionOptions o = small_session("no-preview", {Method::ceob});
  o.ceob_preview = false;
  Session s(std::move(o));
  bool previewed = false;
  ASSERT_TRUE(tick_until(s, [&] {
    const LogEntry* e = s.current(Method::ceob);
    previewed |= e && e->preview;
    return s.settled();
  }));
  EXPECT_FALSE(previewed);
  EXPECT_EQ(s.log().size(), 1u);
}

TEST(EditorSession, AChangeEncodesOnceItsDebounceHasPassed) {
  Session s(small_session("debounce"));
  ASSERT_TRUE(settle(s));
  const std::size_t before = s.log().size();
  cook::CookSettings c = s.settings();
  c.clusters = 3;
  const auto t = Clock::now();
  ASSERT_FALSE(s.propose(c, t));
  EXPECT_EQ(s.settings().clusters, 3u);
  EXPECT_FALSE(s.settled());
  s.tick(t + std::chrono::milliseconds(100)); // within the debounce: nothing starts
  EXPECT_EQ(s.encodes_submitted(), 0u);
  // A second change within the debounce restarts it: only the last value encodes.
  c.clusters = 4;
  ASSERT_FALSE(s.propose(c, t + std::chrono::milliseconds(150)));
  s.tick(t + std::chrono::milliseconds(300)); // 150 ms after the second change: still waiting
  EXPECT_EQ(s.encodes_submitted(), 0u);
  s.tick(t + std::chrono::milliseconds(400));
  EXPECT_EQ(s.encodes_submitted(), 2u); // CPCA and SH
  ASSERT_TRUE(settle(s));
  EXPECT_EQ(s.log().size(), before + 2);
  for (Method m : {Method::cpca, Method::sh}) EXPECT_EQ(s.current(m)->encoding.settings.clusters, 4u);
  for (const LogEntry& e : s.log()) EXPECT_NE(e.encoding.settings.clusters, 3u) << "the value superseded within the debounce encoded";
}

TEST(EditorSession, AStaleResultIsDroppedAndNeverShown) {
  // Hold the worker at the start of generation 2 until generation 3 has been submitted.
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  SessionOptions o = small_session("stale");
  auto entered = std::make_shared<std::atomic<bool>>(false);
  o.before_cook = [released, entered](std::uint64_t generation, Method) {
    if (generation != 2) return;
    *entered = true;
    released.wait();
  };
  Session s(o);
  ASSERT_TRUE(settle(s));
  cook::CookSettings c = s.settings();
  c.clusters = 3;
  ASSERT_FALSE(s.propose(c));
  s.flush();
  ASSERT_TRUE(tick_until(s, [&] { return entered->load(); }, std::chrono::seconds(30))); // generation 2 has started
  c.clusters = 4;
  ASSERT_FALSE(s.propose(c));
  s.flush();
  release.set_value();
  ASSERT_TRUE(settle(s));
  EXPECT_GE(s.dropped_results(), 1u);
  for (const LogEntry& e : s.log()) EXPECT_NE(e.encoding.settings.clusters, 3u) << "a stale result reached the log";
  for (Method m : {Method::cpca, Method::sh}) EXPECT_EQ(s.current(m)->encoding.settings.clusters, 4u);
  // Its folder went with it: only logged encodings (and the cache) remain.
  std::size_t folders = 0;
  for (const auto& d : fs::directory_iterator(o.work_dir))
    if (d.is_directory() && d.path().filename() != "cache") ++folders;
  EXPECT_EQ(folders, s.log().size());
}

TEST(EditorSession, AnInvalidValueIsRefusedWithItsMessageAndChangesNothing) {
  Session s(small_session("invalid"));
  ASSERT_TRUE(settle(s));
  const cook::CookSettings good = s.settings();
  const std::uint64_t generation = s.generation();
  auto refused = [&](cook::CookSettings c, const std::string& key, const std::string& words) {
    const auto issue = s.propose(c);
    ASSERT_TRUE(issue) << key;
    EXPECT_EQ(issue->key, key) << issue->message;
    EXPECT_NE(issue->message.find(words), std::string::npos) << issue->message;
    EXPECT_EQ(s.settings().clusters, good.clusters);
    EXPECT_EQ(s.settings().sparsity, good.sparsity);
    EXPECT_EQ(s.generation(), generation) << "an invalid value scheduled an encode";
  };
  cook::CookSettings c = good;
  c.clusters = 0;
  refused(c, "clusters", "out of range");
  c = good;
  c.epsilon = -0.1;
  refused(c, "error", "out of range");
  c = good;
  c.sparsity = std::array<std::uint32_t, 3>{33, 2, 2}; // 8 x 4 = 32 directions
  refused(c, "sparsity[0]", "32 directions");
  c = good;
  c.chroma_subsample = true; // chroma at 4 x 2 = 8 directions
  c.sparsity = std::array<std::uint32_t, 3>{4, 9, 2};
  refused(c, "sparsity[1]", "halved for chroma");
  std::size_t fewest = SIZE_MAX;
  std::string smallest;
  for (const SceneObjectInfo& o : s.objects())
    if (o.hrdfs < fewest) fewest = o.hrdfs, smallest = o.name;
  c = good;
  c.clusters = fewest + 1;
  refused(c, "clusters", "'" + smallest + "'");
  c = good;
  c.exemplars = static_cast<std::uint32_t>(fewest + 1);
  refused(c, "exemplars", "more than object");
  c = good;
  c.objects[smallest].clusters = fewest + 1;
  refused(c, "objects." + smallest + ".clusters", "more clusters than");
  c = good;
  c.objects["NoSuchObject"].clusters = 2;
  refused(c, "objects.NoSuchObject", "no object");
  c = good;
  c.objects[smallest].chroma_subsample = true; // that object's chroma at 4 x 2 = 8 directions
  c.sparsity = std::array<std::uint32_t, 3>{4, 9, 2};
  refused(c, "objects." + smallest + ".sparsity[1]", "halved for chroma");
  c.objects[smallest].chroma_subsample.reset();
  EXPECT_FALSE(s.validate(c)); // 9 of 32 directions is fine without it
  c = good;
  c.target = cook::QualityTarget{cook::QualityTarget::Kind::psnr, 0.0};
  refused(c, "target_psnr", "out of range");
  c = good;
  c.objects[smallest].target = cook::QualityTarget{cook::QualityTarget::Kind::bytes, 2.5};
  refused(c, "objects." + smallest + ".budget", "whole number");
  // The largest valid values pass.
  c = good;
  c.clusters = fewest;
  c.sparsity = std::array<std::uint32_t, 3>{32, 32, 32};
  EXPECT_FALSE(s.validate(c));
}

TEST(EditorSession, UndoAndRedoRestoreTheParametersAndTheirEncodings) {
  Session s(small_session("undo"));
  ASSERT_TRUE(settle(s));
  const std::size_t original = s.settings().clusters;
  const LogEntry* first = s.current(Method::cpca);
  const std::uint64_t first_id = first->id;
  cook::CookSettings c = s.settings();
  c.clusters = 3;
  ASSERT_FALSE(s.propose(c));
  ASSERT_TRUE(settle(s));
  c.epsilon = 0.01;
  ASSERT_FALSE(s.propose(c));
  ASSERT_TRUE(settle(s));
  EXPECT_FALSE(s.can_redo());

  ASSERT_TRUE(s.undo());
  EXPECT_EQ(s.settings().clusters, 3u);
  EXPECT_EQ(s.settings().epsilon, 0.0);
  ASSERT_TRUE(s.undo());
  EXPECT_EQ(s.settings().clusters, original);
  EXPECT_FALSE(s.can_undo());
  // Encoded before: shown at once from the log, nothing encodes.
  EXPECT_EQ(s.current(Method::cpca)->id, first_id);
  s.flush();
  EXPECT_EQ(s.encodes_submitted(), 0u);
  EXPECT_TRUE(settle(s));

  ASSERT_TRUE(s.redo());
  EXPECT_EQ(s.settings().clusters, 3u);
  ASSERT_TRUE(s.redo());
  EXPECT_EQ(s.settings().epsilon, 0.01);
  EXPECT_FALSE(s.can_redo());
  EXPECT_FALSE(s.redo());
  // A new change after an undo drops the redo history.
  ASSERT_TRUE(s.undo());
  c = s.settings();
  c.clusters = 2;
  c.epsilon = 0.02;
  ASSERT_FALSE(s.propose(c));
  EXPECT_FALSE(s.can_redo());
  // A log row restores its settings (undoably) and its encoding.
  ASSERT_TRUE(s.restore(first_id));
  EXPECT_EQ(s.settings().clusters, original);
  EXPECT_EQ(s.current(Method::cpca)->id, first_id);
  ASSERT_TRUE(s.undo());
  EXPECT_EQ(s.settings().epsilon, 0.02);
  EXPECT_FALSE(s.restore(999999));
}

TEST(EditorSession, ASavedConfigCooksTheSameBytesAsTheEditor) {
  SessionOptions o = small_session("save", {Method::cpca});
  Session s(o);
  ASSERT_TRUE(settle(s));
  cook::CookSettings c = s.settings();
  c.clusters = 3;
  c.sparsity = std::array<std::uint32_t, 3>{6, 3, 2};
  c.objects["Sphere"].clusters = 4;
  // The target mode too: the config holds the target, and the cook searches the same values.
  c.objects["Ground"].target = cook::QualityTarget{cook::QualityTarget::Kind::psnr, 45.0};
  ASSERT_FALSE(s.propose(c));
  ASSERT_TRUE(settle(s));
  const fs::path config = o.work_dir / "saved" / "cook.json";
  fs::create_directories(config.parent_path());
  s.save_config(config);

  cook::CookSettings cooked;
  cook::load_cook_config(config, cooked);
  cooked.scene = testing::scene_path();
  cooked.output_dir = o.work_dir / "saved" / "out";
  const cook::CookReport report = cook::cook_scene(cooked);
  const fs::path slf = cooked.output_dir / "fig4_alpha_0_05.slf";
  ASSERT_TRUE(fs::is_regular_file(slf));
  const std::string editor_bytes = file_bytes(s.current(Method::cpca)->encoding.slf);
  EXPECT_FALSE(editor_bytes.empty());
  EXPECT_TRUE(file_bytes(slf) == editor_bytes) << "slf-cook --config with the saved config cooked other bytes than the editor showed";
  EXPECT_EQ(report.objects.size(), s.current(Method::cpca)->encoding.report.objects.size());

  // The state kept between runs is the same config.
  s.save_state();
  const auto state = Session::load_state(o.work_dir, testing::small_settings());
  ASSERT_TRUE(state);
  EXPECT_EQ(state->clusters, 3u);
  ASSERT_EQ(state->objects.count("Sphere"), 1u);
  EXPECT_EQ(state->objects.at("Sphere").clusters, 4u);
  ASSERT_TRUE(state->objects.count("Ground") && state->objects.at("Ground").target);
  EXPECT_EQ(state->objects.at("Ground").target->value, 45.0);
  for (const cook::CookObjectReport& obj : report.objects) {
    EXPECT_EQ(obj.encodings[0].target.has_value(), obj.name == "Ground") << obj.name;
  }
}

// An object's own method: every view shows that object in it, the others in the view's method.
TEST(EditorSession, AnObjectsOwnMethodIsWhatEveryViewShowsOfIt) {
  Session s(small_session("own_method", {Method::cpca, Method::sh}));
  ASSERT_TRUE(settle(s));
  cook::CookSettings c = s.settings();
  c.objects["Ground"].method = Method::sh;
  ASSERT_FALSE(s.propose(c));
  ASSERT_TRUE(settle(s));
  for (const Method m : {Method::cpca, Method::sh}) {
    const LogEntry* e = s.current(m);
    ASSERT_NE(e, nullptr);
    for (const cook::CookObjectReport& o : e->encoding.report.objects) {
      ASSERT_EQ(o.encodings.size(), 1u);
      EXPECT_EQ(o.encodings[0].method, o.name == "Ground" ? Method::sh : m) << o.name << " in the " << method_name(m) << " view";
    }
  }
  // Saved, it is the config's objects.Ground.method.
  EXPECT_NE(s.config_json({}).find("\"method\": \"sh\""), std::string::npos) << s.config_json({});
}

TEST(EditorSession, ABadSceneIsAFailureNotACrash) {
  SessionOptions o = small_session("bad_scene");
  o.scene = o.work_dir / "broken.gltf";
  fs::create_directories(o.work_dir);
  std::ofstream(o.scene) << "{ not a glTF";
  Session s(o);
  ASSERT_TRUE(settle(s));
  ASSERT_FALSE(s.failures().empty());
  EXPECT_NE(s.failures()[0].message.find("broken.gltf"), std::string::npos) << s.failures()[0].message;
  EXPECT_EQ(s.current(Method::cpca), nullptr);
}

TEST(EditorSession, CancelStopsTheEncodeAndKeepsWhatIsShown) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  SessionOptions o = small_session("cancel");
  o.before_cook = [released](std::uint64_t generation, Method) {
    if (generation == 2) released.wait();
  };
  Session s(o);
  ASSERT_TRUE(settle(s));
  const std::uint64_t shown = s.current(Method::cpca)->id;
  cook::CookSettings c = s.settings();
  c.clusters = 3;
  ASSERT_FALSE(s.propose(c));
  s.flush();
  s.cancel();
  release.set_value();
  ASSERT_TRUE(settle(s));
  EXPECT_TRUE(s.cancelled());
  EXPECT_EQ(s.current(Method::cpca)->id, shown);
  for (const LogEntry& e : s.log()) EXPECT_NE(e.encoding.settings.clusters, 3u);
}

} // namespace
} // namespace slf::editor
