// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/bake/raw_slf_cache.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cooker/trace/bake_test_scenes.h"

namespace slf::cook {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class SlfBakeCache : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("slfkit_cache_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

Scene small_scene() {
  Scene s;
  s.materials.push_back(test::lambert_material(glm::vec3(0.5f)));
  test::add_mesh(s, test::make_quad({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, 0), "floor");
  PunctualLight l;
  l.name = "sphere";
  l.position = {0, 0, 1};
  l.intensity = 2.0f;
  l.radius = 0.1f;
  s.lights.push_back(l);
  return s;
}

ObjectSamples small_samples() {
  ObjectSamples o;
  o.name = "floor";
  o.mesh = 0;
  o.kind = PlacementKind::vertex;
  o.points = {{0, 0, {0.2f, 0.3f}}, {0, 1, {0.1f, 0.1f}}};
  return o;
}

RawSlf small_slf() {
  RawSlf slf = make_raw_slf(3, 4, 2);
  slf.name = "floor";
  slf.peak = 63.5f;
  float v = 0.0f;
  for (HrdfPlane& p : slf.planes)
    for (float& x : p.values) x = (v += 0.37f) - 5.0f;
  return slf;
}

std::vector<char> read_all(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_all(const fs::path& p, const std::vector<char>& bytes) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST_F(SlfBakeCache, RoundTripEquals) {
  const RawSlfCacheKey key = raw_slf_cache_key(small_scene(), small_samples(), BakeParams{});
  EXPECT_EQ(key.hex().size(), 32u);
  const RawSlfCacheLoad before = load_raw_slf(dir_, key);
  EXPECT_FALSE(before.slf);
  EXPECT_NE(before.miss_reason.find("no entry"), std::string::npos);

  const RawSlf slf = small_slf();
  store_raw_slf(dir_, key, slf);
  const RawSlfCacheLoad got = load_raw_slf(dir_, key);
  ASSERT_TRUE(got.slf) << got.miss_reason;
  EXPECT_EQ(got.slf->name, slf.name);
  EXPECT_EQ(got.slf->m1, slf.m1);
  EXPECT_EQ(got.slf->m2, slf.m2);
  EXPECT_EQ(got.slf->n, slf.n);
  EXPECT_EQ(got.slf->peak, slf.peak);
  for (int p = 0; p < 3; ++p) EXPECT_EQ(got.slf->planes[p].values, slf.planes[p].values);
  // Only the entry is left behind, no temporary file.
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1u);
}

TEST_F(SlfBakeCache, AnyInputChangesTheKey) {
  const Scene scene = small_scene();
  const ObjectSamples samples = small_samples();
  const BakeParams params;
  const RawSlfCacheKey base = raw_slf_cache_key(scene, samples, params);
  EXPECT_EQ(raw_slf_cache_key(scene, samples, params), base) << "the key must be a pure function";

  const std::vector<std::pair<const char*, std::function<void(Scene&, ObjectSamples&, BakeParams&)>>> changes{
      {"material factor", [](Scene& s, ObjectSamples&, BakeParams&) { s.materials[0].base_color_factor.x = 0.51f; }},
      {"roughness", [](Scene& s, ObjectSamples&, BakeParams&) { s.materials[0].roughness_factor = 0.9f; }},
      {"light intensity", [](Scene& s, ObjectSamples&, BakeParams&) { s.lights[0].intensity = 2.5f; }},
      {"light radius", [](Scene& s, ObjectSamples&, BakeParams&) { s.lights[0].radius = 0.2f; }},
      {"vertex position", [](Scene& s, ObjectSamples&, BakeParams&) { s.meshes[0].primitives[0].positions[1].z = 1e-3f; }},
      {"environment", [](Scene& s, ObjectSamples&, BakeParams&) { s.environment.kind = Environment::Kind::constant; }},
      {"sample point", [](Scene&, ObjectSamples& o, BakeParams&) { o.points[1].barycentric.y = 0.11f; }},
      {"sample count", [](Scene&, ObjectSamples& o, BakeParams&) { o.points.pop_back(); }},
      {"m1", [](Scene&, ObjectSamples&, BakeParams& p) { p.m1 = 16; }},
      {"mode", [](Scene&, ObjectSamples&, BakeParams& p) { p.mode = BakeMode::per_direction; }},
      {"incident samples", [](Scene&, ObjectSamples&, BakeParams& p) { p.incident_samples = 257; }},
      {"seed", [](Scene&, ObjectSamples&, BakeParams& p) { p.seed = 2; }},
  };
  for (const auto& [what, change] : changes) {
    Scene s = scene;
    ObjectSamples o = samples;
    BakeParams p = params;
    change(s, o, p);
    EXPECT_FALSE(raw_slf_cache_key(s, o, p) == base) << what;
  }
  BakeParams threads = params;
  threads.threads = 7;
  EXPECT_EQ(raw_slf_cache_key(scene, samples, threads), base) << "the output does not depend on the thread count";
}

TEST_F(SlfBakeCache, TruncatedOrFlippedFileIsAMiss) {
  const RawSlfCacheKey key = raw_slf_cache_key(small_scene(), small_samples(), BakeParams{});
  store_raw_slf(dir_, key, small_slf());
  const fs::path path = raw_slf_cache_path(dir_, key);
  const std::vector<char> good = read_all(path);
  for (std::size_t len = 0; len < good.size(); len += 7) {
    write_all(path, std::vector<char>(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(len)));
    const RawSlfCacheLoad got = load_raw_slf(dir_, key);
    EXPECT_FALSE(got.slf) << "truncated to " << len;
    EXPECT_FALSE(got.miss_reason.empty());
  }
  for (std::size_t byte = 0; byte < good.size(); ++byte) {
    std::vector<char> bad = good;
    bad[byte] = static_cast<char>(bad[byte] ^ (1 << (byte % 8)));
    write_all(path, bad);
    EXPECT_FALSE(load_raw_slf(dir_, key).slf) << "bit flip in byte " << byte;
  }
  std::vector<char> longer = good;
  longer.push_back('x');
  write_all(path, longer);
  EXPECT_FALSE(load_raw_slf(dir_, key).slf);
  write_all(path, good);
  EXPECT_TRUE(load_raw_slf(dir_, key).slf);
}

} // namespace
} // namespace slf::cook
