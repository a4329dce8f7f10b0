// SPDX-License-Identifier: Apache-2.0
// The JSON cook config: every key reaches its setting, relative paths anchor at the config's
// folder, and every mistake (unknown key, wrong type, out of range, bad JSON) is a CookError
// naming the file and the key's path.
#include "slf/cook/cook/cook_config.h"

#include <gtest/gtest.h>

namespace slf::cook {
namespace {

namespace fs = std::filesystem;

CookError error_of(const std::string& text, CookSettings s = {}) {
  try {
    apply_cook_config(text, "/cfg/cook.json", s);
  } catch (const CookError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return CookError(CookErrorKind::internal, "", "", "");
}

TEST(CookConfig, EveryKeyReachesItsSetting) {
  CookSettings s;
  CookCliConfig cli;
  apply_cook_config(R"({
    "method": ["cpca", "sh"], "clusters": 5, "exemplars": 7, "sparsity": [9, 5, 3], "error": 0.01, "train_fraction": 0.25,
    "angular": "16x8", "resolution": 20, "spp": 33, "lod_levels": 3, "chroma_subsample": true,
    "cluster_means": false, "placement": "vertex", "environment": [0.5, 1, 2], "seed": 99, "threads": 2,
    "memory_budget_mb": 64, "cache": "cache", "output": "/abs/out", "report": "r.json", "quiet": true, "target_psnr": 48.5,
    "objects": {"Floor": {"resolution": 40, "spp": 12, "clusters": 2, "exemplars": 3, "sparsity": 4, "error": 0.5,
                          "budget": 5000, "train_fraction": 0.75, "chroma_subsample": false,
                          "method": "sh"}}
  })",
                    "/cfg/cook.json", s, &cli);
  EXPECT_EQ(s.methods, (std::vector<Method>{Method::cpca, Method::sh}));
  EXPECT_EQ(s.clusters, 5u);
  EXPECT_EQ(s.exemplars, 7u);
  EXPECT_EQ(s.sparsity, (std::array<std::uint32_t, 3>{9, 5, 3}));
  EXPECT_EQ(s.epsilon, 0.01);
  EXPECT_EQ(s.train_fraction, 0.25);
  EXPECT_EQ(s.bake.m1, 16);
  EXPECT_EQ(s.bake.m2, 8);
  EXPECT_EQ(s.placement.resolution, 20);
  EXPECT_EQ(s.bake.incident_samples, 33);
  EXPECT_EQ(s.lod_levels, 3);
  EXPECT_TRUE(s.chroma_subsample);
  EXPECT_FALSE(s.cluster_means);
  EXPECT_EQ(s.placement.mode, PlacementMode::vertex);
  ASSERT_TRUE(s.environment && s.environment->color);
  EXPECT_EQ(*s.environment->color, glm::vec3(0.5f, 1.0f, 2.0f));
  EXPECT_EQ(s.seed, 99u);
  EXPECT_EQ(s.threads, 2);
  EXPECT_EQ(s.memory_budget_mb, 64u);
  EXPECT_EQ(s.cache_dir, std::filesystem::path("/cfg/cache")); // relative to the config
  EXPECT_EQ(cli.output, std::filesystem::path("/abs/out"));    // absolute stays
  EXPECT_EQ(cli.report, std::filesystem::path("/cfg/r.json"));
  EXPECT_EQ(cli.quiet, true);
  EXPECT_EQ(s.config_file, std::filesystem::path("/cfg/cook.json"));
  ASSERT_EQ(s.objects.count("Floor"), 1u);
  const ObjectOverrides& f = s.objects["Floor"];
  EXPECT_EQ(f.resolution, 40);
  EXPECT_EQ(f.spp, 12);
  EXPECT_EQ(f.clusters, 2u);
  EXPECT_EQ(f.exemplars, 3u);
  EXPECT_EQ(f.sparsity, (std::array<std::uint32_t, 3>{4, 4, 4}));
  EXPECT_EQ(f.epsilon, 0.5);
  ASSERT_TRUE(s.target && f.target);
  EXPECT_EQ(s.target->kind, QualityTarget::Kind::psnr);
  EXPECT_EQ(s.target->value, 48.5);
  EXPECT_EQ(f.target->kind, QualityTarget::Kind::bytes);
  EXPECT_EQ(f.target->value, 5000.0);
  EXPECT_EQ(f.train_fraction, 0.75);
  EXPECT_EQ(f.chroma_subsample, false);
  EXPECT_EQ(f.method, Method::sh);
  EXPECT_NO_THROW(check_cook_settings([&] { CookSettings c = s; c.output_dir = "/o"; return c; }()));
}

TEST(CookConfig, KeysNotGivenKeepTheirValues) {
  CookSettings s;
  s.clusters = 3;
  apply_cook_config(R"({"spp": 8, "environment": "sky.hdr"})", "/cfg/cook.json", s);
  EXPECT_EQ(s.clusters, 3u);
  EXPECT_EQ(s.bake.incident_samples, 8);
  ASSERT_TRUE(s.environment);
  EXPECT_EQ(s.environment->hdr_path, std::filesystem::path("/cfg/sky.hdr"));
  apply_cook_config("{}", "/cfg/cook.json", s);
  EXPECT_EQ(s.bake.incident_samples, 8);
}

TEST(CookConfig, MistakesNameTheFileAndTheKey) {
  struct Case {
    const char* text;
    const char* where;
    const char* what;
  };
  const Case cases[] = {
      {R"({"clusterz": 4})", "clusterz", "unknown key"},
      {R"({"objects": {"Floor": {"resolutoin": 4}}})", "objects.Floor.resolutoin", "unknown key"},
      {R"({"clusters": "4"})", "clusters", "must be an integer"},
      {R"({"clusters": 4.5})", "clusters", "must be an integer"},
      {R"({"clusters": 0})", "clusters", "out of range"},
      {R"({"clusters": 18446744073709551615})", "clusters", "out of range"},
      {R"({"seed": -1})", "seed", "out of range"},
      {R"({"sparsity": [32, 16]})", "sparsity", "needs 3 values"},
      {R"({"sparsity": [32, 0, 16]})", "sparsity[1]", "out of range"},
      {R"({"error": 2})", "error", "out of range"},
      {R"({"train_fraction": 0})", "train_fraction", "out of range (0, 1]"},
      {R"({"angular": "32*16"})", "angular", "is not m1xm2"},
      {R"({"angular": "0x16"})", "angular", "is not m1xm2"},
      {R"({"method": "jpeg"})", "method", "unknown method 'jpeg'"},
      {R"({"method": ["ceob", "ceob"]})", "method[1]", "listed twice"},
      {R"({"method": []})", "method", "names no method"},
      {R"({"placement": "uv"})", "placement", "not auto, texel or vertex"},
      {R"({"environment": [1, -1, 1]})", "environment", "finite and >= 0"},
      {R"({"environment": {"r": 1}})", "environment", "must be [r, g, b]"},
      {R"({"chroma_subsample": 1})", "chroma_subsample", "true or false"},
      {R"({"cluster_means": "no"})", "cluster_means", "true or false"},
      {R"({"objects": {"Floor": 4}})", "objects.Floor", "must be a JSON object"},
      {R"({"objects": {"Floor": {"resolution": 9000}}})", "objects.Floor.resolution", "out of range"},
      {R"({"cache": ""})", "cache", "must not be empty"},
      {R"({"target_psnr": 0})", "target_psnr", "out of range (0, 200]"},
      {R"({"target_psnr": "50"})", "target_psnr", "must be a number"},
      {R"({"budget": 0})", "budget", "not a whole number in [1,"},
      {R"({"budget": 1.5})", "budget", "must be an integer"},
      {R"({"target_psnr": 50, "budget": 1000})", "budget", "not both"},
      {R"({"objects": {"Floor": {"target_psnr": 500}}})", "objects.Floor.target_psnr", "out of range"},
      {R"({"objects": {"Floor": {"train_fraction": 1.5}}})", "objects.Floor.train_fraction", "out of range (0, 1]"},
      {R"({"objects": {"Floor": {"chroma_subsample": "yes"}}})", "objects.Floor.chroma_subsample", "true or false"},
      {R"({"objects": {"Floor": {"method": "jpeg"}}})", "objects.Floor.method", "unknown method 'jpeg'"},
      {R"({"objects": {"Floor": {"target_psnr": 40, "budget": 9}}})", "objects.Floor.budget", "not both"},
      {R"([1, 2])", "(top level)", "must be a JSON object"},
  };
  for (const Case& c : cases) {
    const CookError e = error_of(c.text);
    EXPECT_EQ(e.kind(), CookErrorKind::invalid_arguments) << c.text;
    EXPECT_EQ(e.file(), "/cfg/cook.json") << c.text;
    EXPECT_EQ(e.where(), c.where) << c.text;
    EXPECT_NE(e.what_only().find(c.what), std::string::npos) << c.text << ": " << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("/cfg/cook.json: " + std::string(c.where) + ": ", 0), 0u) << e.what();
  }
  const CookError bad = error_of("{\"clusters\": 4,\n,}");
  EXPECT_NE(bad.what_only().find("line 2"), std::string::npos) << bad.what();
  // Found by fuzz.cook_config_fuzz (tests/fuzz/regressions/cook_config_fuzz): a number beyond
  // double's range is nlohmann's out_of_range, not a parse_error, and escaped the reader.
  const CookError huge = error_of(R"({"error": 7777777e7777777777})");
  EXPECT_EQ(huge.kind(), CookErrorKind::invalid_arguments);
  EXPECT_EQ(huge.file(), "/cfg/cook.json");
  EXPECT_NE(huge.what_only().find("invalid JSON"), std::string::npos) << huge.what();
}

// What cook_config_json writes, apply_cook_config reads back into the same settings (the
// editor's "Save config"; slf-cook --config then cooks the same bytes).
TEST(CookConfig, WrittenConfigReadsBackIntoTheSameSettings) {
  CookSettings s;
  s.methods = {Method::sh, Method::ceob};
  s.clusters = 6;
  s.exemplars = 11;
  s.sparsity = std::array<std::uint32_t, 3>{24, 12, 6};
  s.epsilon = 0.0123456789;
  s.train_fraction = 0.3;
  s.bake.m1 = 16;
  s.bake.m2 = 8;
  s.placement.resolution = 40;
  s.placement.mode = PlacementMode::texel;
  s.bake.incident_samples = 77;
  s.lod_levels = 3;
  s.chroma_subsample = true;
  s.cluster_means = false;
  ImportOptions::EnvironmentOverride environment;
  environment.color = glm::vec3(0.1f, 0.25f, 3.0f);
  s.environment = environment;
  s.seed = 12345678901ull;
  s.cache_dir = "/cfg/cache";
  s.objects["Floor"].resolution = 12;
  s.objects["Floor"].clusters = 3;
  s.objects["Floor"].sparsity = std::array<std::uint32_t, 3>{4, 2, 2};
  s.objects["Floor"].epsilon = 0.5;
  s.objects["Ring"].spp = 9;
  s.objects["Ring"].exemplars = 5;
  s.target = QualityTarget{QualityTarget::Kind::psnr, 47.25};
  s.objects["Ring"].target = QualityTarget{QualityTarget::Kind::bytes, 123456.0};
  s.objects["Ring"].train_fraction = 0.125;
  s.objects["Ring"].chroma_subsample = false;
  s.objects["Ring"].method = Method::cpca;
  CookCliConfig cli;
  cli.output = "/elsewhere/out";
  cli.report = "/cfg/r/report.json";
  cli.quiet = true;
  const std::string text = cook_config_json(s, "/cfg", &cli);
  EXPECT_NE(text.find("\"cache\": \"cache\""), std::string::npos) << text; // relative below the config's folder
  EXPECT_NE(text.find("\"output\": \"/elsewhere/out\""), std::string::npos) << text;

  CookSettings back;
  CookCliConfig back_cli;
  apply_cook_config(text, "/cfg/cook.json", back, &back_cli);
  EXPECT_EQ(back.methods, s.methods);
  EXPECT_EQ(back.clusters, s.clusters);
  EXPECT_EQ(back.exemplars, s.exemplars);
  EXPECT_EQ(back.sparsity, s.sparsity);
  EXPECT_EQ(back.epsilon, s.epsilon); // exactly: the JSON number is the shortest round-trip form
  EXPECT_EQ(back.train_fraction, 0.3);
  EXPECT_EQ(back.bake.m1, 16);
  EXPECT_EQ(back.bake.m2, 8);
  EXPECT_EQ(back.placement.resolution, 40);
  EXPECT_EQ(back.placement.mode, PlacementMode::texel);
  EXPECT_EQ(back.bake.incident_samples, 77);
  EXPECT_EQ(back.lod_levels, 3);
  EXPECT_TRUE(back.chroma_subsample);
  EXPECT_FALSE(back.cluster_means);
  ASSERT_TRUE(back.environment && back.environment->color);
  EXPECT_EQ(*back.environment->color, *s.environment->color);
  EXPECT_EQ(back.seed, s.seed);
  EXPECT_EQ(back.cache_dir, fs::path("/cfg/cache"));
  EXPECT_EQ(back_cli.output, cli.output);
  EXPECT_EQ(back_cli.report, cli.report);
  EXPECT_EQ(back_cli.quiet, true);
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(back.objects["Floor"].resolution, 12);
  EXPECT_EQ(back.objects["Floor"].clusters, 3u);
  EXPECT_EQ(back.objects["Floor"].sparsity, s.objects["Floor"].sparsity);
  EXPECT_EQ(back.objects["Floor"].epsilon, 0.5);
  EXPECT_FALSE(back.objects["Floor"].exemplars);
  EXPECT_EQ(back.objects["Ring"].spp, 9);
  EXPECT_EQ(back.objects["Ring"].exemplars, 5u);
  ASSERT_TRUE(back.target);
  EXPECT_EQ(back.target->kind, QualityTarget::Kind::psnr);
  EXPECT_EQ(back.target->value, 47.25);
  ASSERT_TRUE(back.objects["Ring"].target);
  EXPECT_EQ(back.objects["Ring"].target->kind, QualityTarget::Kind::bytes);
  EXPECT_EQ(back.objects["Ring"].target->value, 123456.0);
  EXPECT_FALSE(back.objects["Floor"].target);
  EXPECT_EQ(back.objects["Ring"].train_fraction, 0.125);
  EXPECT_EQ(back.objects["Ring"].chroma_subsample, false);
  EXPECT_EQ(back.objects["Ring"].method, Method::cpca);
  EXPECT_FALSE(back.objects["Floor"].method);
  EXPECT_FALSE(back.objects["Floor"].train_fraction);
  EXPECT_FALSE(back.objects["Floor"].chroma_subsample);
  // Defaults left unset stay unset: the method's own k and t.
  CookSettings plain;
  CookSettings plain_back;
  apply_cook_config(cook_config_json(plain, "/cfg"), "/cfg/cook.json", plain_back);
  EXPECT_FALSE(plain_back.exemplars);
  EXPECT_FALSE(plain_back.sparsity);
  EXPECT_FALSE(plain_back.environment);
  EXPECT_FALSE(plain_back.target);
}

TEST(CookConfig, AngularParsesOnlyWellFormedSizes) {
  EXPECT_EQ(parse_angular("32x16"), (std::pair<int, int>{32, 16}));
  EXPECT_EQ(parse_angular("1x1"), (std::pair<int, int>{1, 1}));
  for (const char* bad : {"", "x", "32x", "x16", "32x16x", "32 x16", "-1x4", "257x4", "4x0", "3.5x2"})
    EXPECT_FALSE(parse_angular(bad)) << bad;
}

} // namespace
} // namespace slf::cook
