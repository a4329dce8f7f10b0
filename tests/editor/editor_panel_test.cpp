// SPDX-License-Identifier: Apache-2.0
// The panel through ImGui frames with no backend (the display size and time set each frame, no
// renderer) on the shared headless GL context: it opens a scene into its views and the
// reference, a value typed into a control that cannot be applied shows its message in the
// panel's text and changes nothing, a valid one re-encodes and reaches the views, the error
// and wipe views change what the compare image shows, and the statistics are the cook's.
#include "slf/editor/editor_panel.h"
#include "slf/editor/headless_imgui.h"

#include <cmath>

#include <gtest/gtest.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "editor/editor_test_scene.h"
#include "runtime/gl/gl_test_util.h"

namespace slf::editor {
namespace {

class EditorPanelTest : public ::testing::Test {
protected:
  void SetUp() override {
    SLF_REQUIRE_GL();
    create_headless_imgui();
  }
  void TearDown() override {
    if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  }
  // One frame; returns the messages the panel put on screen, one a line.
  std::string frame(EditorPanel& panel) {
    ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
    ImGui::NewFrame();
    panel.draw();
    ImGui::Render();
    std::string text;
    for (const std::string& m : panel.shown_messages()) text += m + "\n";
    return text;
  }
  bool settle(EditorPanel& panel) {
    const auto start = Clock::now();
    while (Clock::now() - start < std::chrono::seconds(180)) {
      frame(panel);
      if (panel.settled()) return true;
    }
    return false;
  }
  static ReferenceOptions reference() {
    ReferenceOptions r;
    r.scene = testing::scene_path();
    r.width = 64;
    r.height = 48;
    r.max_spp = 4;
    return r;
  }
  static ViewSettings views() {
    ViewSettings v;
    v.sources = {static_cast<int>(Method::cpca), static_cast<int>(Method::sh), kReferenceView};
    v.width = 64;
    v.height = 48;
    return v;
  }
};

double mean_abs_difference(const cook::RgbImage& a, const cook::RgbImage& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) sum += std::abs(static_cast<double>(a.pixels[i][c] - b.pixels[i][c]));
  return sum / static_cast<double>(a.pixels.size());
}

cook::RgbImage tile(const cook::RgbImage& strip, int index, int w, int h, int gap = 4) {
  cook::RgbImage t{w, h, std::vector<glm::vec3>(static_cast<std::size_t>(w * h))};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) t.at(x, y) = strip.at(index * (w + gap) + x, y);
  return t;
}

TEST_F(EditorPanelTest, OpensComparesAndRefusesWhatCannotBeApplied) {
  Session session(testing::small_session("panel"));
  EditorPanel panel(session, reference(), views());
  ASSERT_TRUE(settle(panel)) << "the panel did not settle";
  ASSERT_TRUE(panel.errors().empty()) << panel.errors()[0];

  // Every view drew, and the method views are measured against the reference.
  const std::vector<ViewStats> stats = panel.stats();
  ASSERT_EQ(stats.size(), 3u);
  for (const ViewStats& s : stats) EXPECT_TRUE(s.ready) << s.name;
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(std::isfinite(stats[i].image_psnr)) << stats[i].name;
    EXPECT_GT(stats[i].image_psnr, 10.0) << stats[i].name;
    EXPECT_EQ(stats[i].bytes, session.current(static_cast<Method>(stats[i].source))->bytes);
  }
  EXPECT_EQ(stats[2].reference_spp, 4);
  const cook::RgbImage strip = panel.compare_image();
  ASSERT_EQ(strip.width, 3 * 64 + 2 * 4);
  ASSERT_EQ(strip.height, 48);
  const cook::RgbImage cpca = tile(strip, 0, 64, 48), sh = tile(strip, 1, 64, 48), ref = tile(strip, 2, 64, 48);
  const cook::RgbImage black{64, 48, std::vector<glm::vec3>(64 * 48, glm::vec3(0.0f))};
  EXPECT_GT(mean_abs_difference(cpca, black), 1e-3) << "the CPCA view is blank";
  EXPECT_GT(mean_abs_difference(ref, black), 1e-3) << "the reference is blank";
  EXPECT_GT(mean_abs_difference(cpca, sh), 1e-5) << "CPCA and SH drew the same pixels";

  // A value that cannot be applied: its message is on screen, nothing changes, nothing encodes.
  const std::uint64_t generation = session.generation();
  cook::CookSettings bad = session.settings();
  bad.clusters = 0;
  const auto issue = panel.edit(bad);
  ASSERT_TRUE(issue);
  EXPECT_EQ(issue->key, "clusters");
  const std::string text = frame(panel);
  EXPECT_NE(text.find(issue->message), std::string::npos) << "the panel did not show: " << issue->message << "\nit showed:\n" << text;
  EXPECT_EQ(session.generation(), generation);
  EXPECT_NE(session.settings().clusters, 0u);

  // A valid value: encoded and on screen once settled, with the cook's numbers.
  cook::CookSettings good = session.settings();
  good.clusters = 3;
  EXPECT_FALSE(panel.edit(good));
  EXPECT_TRUE(frame(panel).find(issue->message) == std::string::npos) << "the old message stayed";
  ASSERT_TRUE(settle(panel));
  const LogEntry* e = session.current(Method::cpca);
  EXPECT_EQ(e->encoding.settings.clusters, 3u);
  EXPECT_EQ(panel.stats()[0].log_id, e->id);
  const nlohmann::json j = nlohmann::json::parse(panel.stats_json());
  EXPECT_EQ(j["views"][0]["bytes"].get<std::size_t>(), e->bytes);
  EXPECT_EQ(j["settings"]["clusters"].get<int>(), 3);

  // F flips view 1 once per press, however long it is held (ImGui repeats a held key after
  // 0.275 s, every 0.05 s: 40 frames at 60 Hz would have flipped it back and forth).
  const bool flipped_before = panel.view_settings().flipped;
  ImGui::GetIO().KeysDown['F'] = true;
  for (int f = 0; f < 40; ++f) {
    frame(panel);
    ASSERT_NE(panel.view_settings().flipped, flipped_before) << "frame " << f << " of holding F";
  }
  ImGui::GetIO().KeysDown['F'] = false;
  frame(panel);
  EXPECT_NE(panel.view_settings().flipped, flipped_before);
  ImGui::GetIO().KeysDown['F'] = true; // a second press flips it back
  frame(panel);
  ImGui::GetIO().KeysDown['F'] = false;
  frame(panel);
  EXPECT_EQ(panel.view_settings().flipped, flipped_before);

  // The target mode: a PSNR for the Sphere that CPCA reaches below its current t; the search's
  // outcome is on screen and in the statistics, and the encoding meets it.
  // (Copies: the log entry `e` points to may move when the log grows.)
  const double reached = e->encoding.report.objects[0].encodings[0].rgb.psnr_eq5;
  const std::uint32_t t_before = e->encoding.report.objects[0].encodings[0].sparsity[0];
  cook::CookSettings target = session.settings();
  target.objects["Sphere"].target = cook::QualityTarget{cook::QualityTarget::Kind::psnr, reached - 3.0};
  EXPECT_FALSE(panel.edit(target));
  ASSERT_TRUE(settle(panel));
  const std::string shown = frame(panel);
  EXPECT_NE(shown.find("CPCA Sphere >= "), std::string::npos) << shown;
  const cook::CookObjectReport& sphere = session.current(Method::cpca)->encoding.report.objects[0];
  ASSERT_TRUE(sphere.encodings[0].target);
  EXPECT_TRUE(sphere.encodings[0].target->met);
  EXPECT_GE(sphere.encodings[0].rgb.psnr_eq5, reached - 3.0);
  EXPECT_LT(sphere.encodings[0].sparsity[0], t_before) << "3 dB to spare and the search kept every component";
  const nlohmann::json jt = nlohmann::json::parse(panel.stats_json());
  EXPECT_TRUE(jt["views"][0]["objects"][0]["target"]["met"].get<bool>());
  EXPECT_FALSE(jt["views"][0]["objects"][1].contains("target"));

  // Error views: the difference of the reference itself would be black; a method's is not its radiance.
  ViewSettings v = panel.view_settings();
  v.error = ErrorView::heat_map;
  panel.set_view_settings(v);
  ASSERT_TRUE(settle(panel));
  const cook::RgbImage heat = tile(panel.compare_image(), 0, 64, 48);
  EXPECT_GT(mean_abs_difference(heat, tile(strip, 0, 64, 48)), 1e-3) << "the heat map shows the radiance";
  EXPECT_TRUE(frame(panel).find("luminance error") != std::string::npos) << "no heat map scale on screen";
  // The wipe: one view-sized image, left of the split from view 1, right of it from view 2.
  v.error = ErrorView::off;
  v.wipe = true;
  v.wipe_left = 0;
  v.wipe_right = 2;
  v.wipe_x = 0.5f;
  panel.set_view_settings(v);
  ASSERT_TRUE(settle(panel));
  const cook::RgbImage w = panel.compare_image();
  ASSERT_EQ(w.width, 64);
  EXPECT_EQ(w.at(10, 20), panel.compare_image().at(10, 20));
  v.wipe = false;
  panel.set_view_settings(v);
  ASSERT_TRUE(settle(panel));
  const cook::RgbImage again = panel.compare_image();
  EXPECT_EQ(w.at(10, 20), tile(again, 0, 64, 48).at(10, 20));
  EXPECT_EQ(w.at(50, 20), tile(again, 2, 64, 48).at(50, 20));
}

} // namespace
} // namespace slf::editor
