// SPDX-License-Identifier: Apache-2.0
// cook_scene end to end on a small generated scene: every method's asset validates, loads and
// decodes (CPU reference) to exactly the encoder's own reconstruction; outputs do not depend on
// the thread count or on the caches; the caches skip exactly the work whose inputs did not
// change (counted, not timed); the cooked glTF references the asset and keeps the input's
// names, extras and unknown extensions; failures and cancels leave existing outputs intact.
#include "slf/cook/cook/cook.h"
#include "slf/cook/encode/codecs/ceob.h"

#include <algorithm>
#include <chrono>
#include <fstream>

#include <gtest/gtest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cooker/import/gltf_test_util.h"
#include "slf/cook/bake/raw_slf_cache.h"
#include "slf/format/slf_reader.h"

namespace slf::cook {
namespace {

using testing::GltfBuilder;
using testing::kUShort;
using nlohmann::json;
namespace fs = std::filesystem;

// A floor quad with UVs (texel placement), a box without UVs (vertex placement) standing on it,
// a point light; names, extras and an unknown extension for the glTF round trip.
fs::path write_scene(const fs::path& dir, const std::string& name = "scene") {
  GltfBuilder b;
  const int floor_pos = b.floats({-1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1}, "VEC3", 3);
  const int floor_nrm = b.floats({0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0}, "VEC3", 3);
  const int floor_uv = b.floats({0, 0, 1, 0, 1, 1, 0, 1}, "VEC2", 2);
  const int floor_idx = b.accessor(b.view(std::vector<std::uint16_t>{0, 2, 1, 0, 3, 2}), kUShort, 6, "SCALAR");
  b.mesh_node({{"attributes", {{"POSITION", floor_pos}, {"NORMAL", floor_nrm}, {"TEXCOORD_0", floor_uv}}},
               {"indices", floor_idx},
               {"material", 0}},
              {{"name", "Floor"}, {"extras", {{"tag", "keep-me"}}}});
  // A box (8 shared vertices: smooth-ish normals generated), 0.4 m, on the floor.
  std::vector<float> box;
  for (int i = 0; i < 8; ++i) {
    box.push_back((i & 1) ? 0.2f : -0.2f);
    box.push_back((i & 2) ? 0.4f : 0.0f);
    box.push_back((i & 4) ? 0.2f : -0.2f);
  }
  const std::vector<std::uint16_t> faces{0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1,
                                         2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3};
  const int box_pos = b.floats(box, "VEC3", 3);
  const int box_idx = b.accessor(b.view(faces), kUShort, faces.size(), "SCALAR");
  b.mesh_node({{"attributes", {{"POSITION", box_pos}}}, {"indices", box_idx}, {"material", 1}},
              {{"name", "Box"}, {"extensions", {{"VENDOR_unknown_thing", {{"answer", 42}}}}}});
  b.doc["meshes"][1]["name"] = "BoxMesh";
  b.doc["materials"] = json::array({json{{"name", "Concrete"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.6, 0.6, 0.6, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}}},
                                    json{{"name", "Gold"}, {"extras", {{"slf_conductor", "gold"}}},
                                         {"pbrMetallicRoughness", {{"metallicFactor", 1.0}, {"roughnessFactor", 0.5}}}}});
  b.doc["extensionsUsed"] = json::array({"KHR_lights_punctual", "VENDOR_unknown_thing"});
  b.doc["extensions"] = {{"KHR_lights_punctual", {{"lights", json::array({json{{"type", "point"}, {"intensity", 4.0}, {"extras", {{"radius", 0.1}}}}})}}}};
  b.doc["nodes"].push_back({{"name", "Lamp"}, {"translation", {0.3, 1.2, 0.2}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  b.doc["scenes"][0]["nodes"].push_back(2);
  b.doc["asset"]["extras"] = {{"author", "cook_test"}};
  return b.write(dir, name);
}

CookSettings small_settings(const fs::path& scene, const fs::path& out) {
  CookSettings s;
  s.scene = scene;
  s.output_dir = out;
  s.clusters = 3;
  s.exemplars = 3;
  s.sparsity = {6, 3, 3};
  s.lod_levels = 3;
  s.placement.resolution = 4;
  s.bake.m1 = 8;
  s.bake.m2 = 4;
  s.bake.cell_strata = 1;
  s.bake.incident_samples = 8;
  s.bake.max_bounces = 2;
  s.threads = 1;
  return s;
}

std::vector<unsigned char> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class CookTest : public testing::TempDirTest {};

TEST_F(CookTest, EveryMethodCooksAnAssetThatDecodesToTheEncodersReconstruction) {
  const fs::path scene = write_scene(dir_ / "in");
  CookSettings s = small_settings(scene, dir_ / "out");
  s.methods = {Method::ceob, Method::cpca, Method::sh, Method::ksvd};
  s.sparsity = {3, 2, 2}; // K-SVD needs t <= k = 3
  s.cache_dir = dir_ / "cache";
  const CookReport report = cook_scene(s);
  ASSERT_EQ(report.objects.size(), 2u);
  EXPECT_EQ(report.bakes, 2u);
  EXPECT_EQ(report.clusterings, 2u); // once per object, shared by CEOB, CPCA and K-SVD
  EXPECT_EQ(report.encodes, 8u);
  EXPECT_EQ(report.objects[0].name, "Floor");
  EXPECT_EQ(report.objects[0].resolution, 4);
  EXPECT_NE(report.objects[1].placement.find("vertex"), std::string::npos) << report.objects[1].placement;

  for (std::size_t m = 0; m < s.methods.size(); ++m) {
    const fs::path slf = dir_ / "out" / fmt::format("scene.{}.slf", method_name(s.methods[m]));
    ASSERT_TRUE(fs::exists(slf)) << slf;
    EXPECT_TRUE(validate_file(slf).empty()) << slf;
    const Result<SlfAsset> asset = load_asset(slf);
    ASSERT_TRUE(asset.ok()) << asset.error().message();
    ASSERT_EQ(asset.value().objects.size(), 2u);
    for (std::size_t o = 0; o < 2; ++o) {
      const SlfObject& object = asset.value().objects[o];
      const CookObjectReport::Encoding& enc = report.objects[o].encodings[m];
      ASSERT_EQ(enc.method, s.methods[m]);
      // The encoder's own reconstruction, from the same RawSlf (out of the cache) and parameters.
      const RawSlfCacheLoad raw = load_raw_slf(s.cache_dir, raw_slf_cache_key(import_gltf(scene),
          place_samples(import_gltf(scene), s.placement)[o], [&] { BakeParams b = s.bake; b.seed = s.seed; return b; }()));
      ASSERT_TRUE(raw.slf) << raw.miss_reason;
      // The texel (Floor) or vertex (box) -> HRDF lookup of sample placement is stored (format 1.1).
      const std::vector<std::int32_t> lookup = place_samples(import_gltf(scene), s.placement)[o].lookup;
      EXPECT_FALSE(lookup.empty());
      EXPECT_EQ(object.placement.lookup, lookup) << method_name(s.methods[m]) << " object " << o;
      for (int p = 0; p < 3; ++p) {
        const EncodedPlane& loaded = object.planes[p].encoded;
        ASSERT_EQ(validate(loaded), "");
        const PlaneMetrics measured = compare_planes(raw.slf->planes[p], decode_plane(loaded), raw.slf->peak);
        // Bit-exact: the file holds exactly the fp16 values the encoder measured with.
        EXPECT_EQ(measured.rmse, enc.planes[p].rmse) << method_name(s.methods[m]) << " object " << o << " plane " << p;
        EXPECT_EQ(object.planes[p].metrics.rmse, enc.planes[p].rmse);
      }
      // LOD 0 is the full encoding; coarser levels keep fewer coefficients and never do better
      // than the full one by more than rounding (CEOB, CPCA and K-SVD prefixes are the best
      // truncations of their own encodings; SH's are band-limited fits).
      ASSERT_EQ(enc.lod.size(), 3u);
      EXPECT_EQ(enc.lod[0].rgb.rmse, enc.rgb.rmse);
      EXPECT_LE(enc.lod[1].coefficients[0], enc.lod[0].coefficients[0]);
      if (s.methods[m] != Method::sh) {
        EXPECT_GE(enc.lod[1].rgb.rmse, enc.lod[0].rgb.rmse * (1 - 1e-6));
      }
      for (int p = 0; p < 3; ++p) {
        const EncodedPlane& e = object.planes[p].encoded;
        const std::size_t kept = enc.lod[1].coefficients[p];
        double dropped = 0.0;
        for (std::size_t i = 0; i < e.n(); ++i)
          for (std::size_t j = e.coefficient_offset[i]; j < e.coefficient_offset[i + 1]; ++j) {
            const std::size_t rank = j - e.coefficient_offset[i];
            // CEOB and K-SVD store each HRDF's coefficients by descending magnitude (LOD order).
            if ((s.methods[m] == Method::ceob || s.methods[m] == Method::ksvd) && rank > 0) {
              EXPECT_LE(std::abs(e.coefficients[j].value), std::abs(e.coefficients[j - 1].value));
            }
            if (rank >= kept) dropped += double(e.m1 * e.m2) * e.coefficients[j].value * e.coefficients[j].value;
          }
        // CEOB's exemplars are orthogonal, so (Parseval) cutting a level adds exactly the
        // squares of the dropped coefficients to the error, m1 m2 times the stored squares at
        // the storage scale (codec.h); fp16 pairs are orthogonal to about 1e-3.
        if (s.methods[m] == Method::ceob) {
          const double sse0 = enc.lod[0].planes[p].sum_squared_error, sse1 = enc.lod[1].planes[p].sum_squared_error;
          EXPECT_NEAR(sse1, sse0 + dropped, 0.01 * (sse0 + dropped) + 1e-9) << "object " << o << " plane " << p;
        }
      }
    }
  }
}

TEST_F(CookTest, OutputIsByteIdenticalForAnyThreadCountAndWithTheCaches) {
  const fs::path scene = write_scene(dir_ / "in");
  CookSettings a = small_settings(scene, dir_ / "a");
  a.methods = {Method::ceob, Method::cpca};
  a.threads = 1;
  cook_scene(a);
  CookSettings b = a;
  b.output_dir = dir_ / "b";
  b.threads = 2;
  b.cache_dir = dir_ / "cache";
  cook_scene(b);
  CookSettings c = b;
  c.output_dir = dir_ / "c"; // everything from the caches
  const CookReport rc = cook_scene(c);
  EXPECT_EQ(rc.bakes + rc.clusterings + rc.encodes, 0u);
  for (const char* f : {"scene.ceob.slf", "scene.cpca.slf", "scene.ceob.gltf", "scene.bin"}) {
    EXPECT_EQ(bytes_of(dir_ / "a" / f), bytes_of(dir_ / "b" / f)) << f;
    EXPECT_EQ(bytes_of(dir_ / "a" / f), bytes_of(dir_ / "c" / f)) << f;
  }
}

TEST_F(CookTest, CachesSkipExactlyTheWorkWhoseInputsDidNotChange) {
  const fs::path scene = write_scene(dir_ / "in");
  CookSettings s = small_settings(scene, dir_ / "out");
  s.cache_dir = dir_ / "cache";
  const CookReport first = cook_scene(s);
  EXPECT_EQ(first.bakes, 2u);
  EXPECT_EQ(first.encodes, 2u);

  const CookReport again = cook_scene(s); // nothing changed: no bake, no clustering, no encoding
  EXPECT_EQ(again.bakes, 0u);
  EXPECT_EQ(again.clusterings, 0u);
  EXPECT_EQ(again.encodes, 0u);
  EXPECT_TRUE(again.objects[0].cache_hit);
  EXPECT_TRUE(again.objects[0].encodings[0].cache_hit);
  // Each object's bake is named in the report, in the cache, and it is that object's.
  for (std::size_t o = 0; o < again.objects.size(); ++o) {
    EXPECT_EQ(again.objects[o].bake_cache_entry, first.objects[o].bake_cache_entry);
    ASSERT_TRUE(fs::is_regular_file(again.objects[o].bake_cache_entry)) << again.objects[o].bake_cache_entry;
    EXPECT_EQ(again.objects[o].bake_cache_entry.parent_path(), s.cache_dir);
    const RawSlfCacheLoad entry = load_raw_slf_file(again.objects[o].bake_cache_entry);
    ASSERT_TRUE(entry.slf) << entry.miss_reason;
    EXPECT_EQ(entry.slf->n, again.objects[o].hrdfs);
    EXPECT_EQ(entry.slf->name, again.objects[o].name);
  }
  EXPECT_NE(again.objects[0].bake_cache_entry, again.objects[1].bake_cache_entry);

  CookSettings codec = s; // codec parameters only: re-encode from the cached RawSlf and clusters
  codec.sparsity = {5, 3, 3};
  const CookReport recode = cook_scene(codec);
  EXPECT_EQ(recode.bakes, 0u);
  EXPECT_EQ(recode.encodes, 2u);
  EXPECT_EQ(recode.clusterings, 0u);
  // ... and the same bytes as a cook that clustered afresh.
  CookSettings fresh = codec;
  fresh.cache_dir.clear();
  fresh.output_dir = dir_ / "fresh";
  const CookReport clustered = cook_scene(fresh);
  EXPECT_EQ(clustered.clusterings, 2u);
  EXPECT_EQ(bytes_of(dir_ / "out" / "scene.slf"), bytes_of(dir_ / "fresh" / "scene.slf"));

  CookSettings tau = s; // tau: re-cluster
  tau.clusters = 2;
  EXPECT_EQ(cook_scene(tau).clusterings, 2u);
  // SH does not cluster: a change of tau neither clusters nor re-encodes it, and its record says
  // one cluster.
  CookSettings sh = s;
  sh.methods = {Method::sh, Method::cpca};
  const CookReport sh_first = cook_scene(sh);
  EXPECT_EQ(sh_first.objects[0].encodings[0].clusters, 1u);
  for (const std::string& w : sh_first.warnings) EXPECT_EQ(w.find("fewer than tau"), std::string::npos) << w;
  // ... and CPCA after it is clustered with tau, exactly as a cook of CPCA alone (the clusters
  // once came from the object's first job, SH's, with one cluster).
  EXPECT_EQ(sh_first.objects[0].encodings[1].clusters, s.clusters);
  CookSettings cpca_alone = s;
  cpca_alone.methods = {Method::cpca};
  cpca_alone.cache_dir.clear();
  cpca_alone.output_dir = dir_ / "cpca-alone";
  cook_scene(cpca_alone);
  EXPECT_EQ(bytes_of(dir_ / "out" / "scene.cpca.slf"), bytes_of(dir_ / "cpca-alone" / "scene.slf"));
  sh.clusters = 2;
  const CookReport sh_tau = cook_scene(sh);
  EXPECT_TRUE(sh_tau.objects[0].encodings[0].cache_hit);
  EXPECT_TRUE(sh_tau.objects[1].encodings[0].cache_hit);
  EXPECT_EQ(sh_tau.encodes, 2u); // CPCA's, one per object
  EXPECT_EQ(sh_tau.clusterings, 0u); // the clusters at tau = 2 are in the cache from the cook above
  // A damaged clustering entry is a miss, never an error or wrong clusters.
  for (const auto& e : fs::directory_iterator(dir_ / "cache"))
    if (e.path().extension() == ".clusters") {
      std::fstream f(e.path(), std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(20);
      f.put('\x7f');
    }
  codec.sparsity = {4, 2, 2}; // not encoded yet: it needs the clusters
  const CookReport damaged = cook_scene(codec);
  EXPECT_EQ(damaged.clusterings, 2u);

  CookSettings one = s; // a per-object override touches only that object
  one.objects["Floor"].exemplars = 2;
  const CookReport single = cook_scene(one);
  EXPECT_EQ(single.bakes, 0u);
  EXPECT_EQ(single.encodes, 1u);
  // ... the training fraction and chroma subsampling too; the Floor alone gets half-resolution
  // chroma planes.
  CookSettings own = s;
  own.objects["Floor"].train_fraction = 0.75;
  EXPECT_EQ(cook_scene(own).encodes, 1u);
  own.objects["Floor"].chroma_subsample = true;
  EXPECT_EQ(cook_scene(own).encodes, 1u);
  const Result<SlfAsset> sub = load_asset(dir_ / "out" / "scene.slf");
  ASSERT_TRUE(sub.ok());
  EXPECT_EQ(sub.value().objects[0].planes[1].encoded.subsample, 2);
  EXPECT_EQ(sub.value().objects[0].planes[0].encoded.subsample, 1);
  EXPECT_EQ(sub.value().objects[1].planes[1].encoded.subsample, 1);

  CookSettings bake = s; // a bake parameter: re-bake (and so re-encode) everything
  bake.bake.incident_samples = 4;
  const CookReport rebake = cook_scene(bake);
  EXPECT_EQ(rebake.bakes, 2u);
  EXPECT_EQ(rebake.encodes, 2u);

  CookSettings res = s; // the floor's resolution: only the floor re-bakes
  res.objects["Floor"].resolution = 3;
  const CookReport floor = cook_scene(res);
  EXPECT_EQ(floor.bakes, 1u);
  EXPECT_EQ(floor.encodes, 1u);
  EXPECT_EQ(floor.objects[0].resolution, 3);
}

// The target mode: CEOB searches epsilon and CPCA t for each object; the chosen encodings meet
// the target, the report lists the trials, a cook given the chosen values explicitly writes the
// same bytes (what the editor finds, the build reproduces), and a re-cook through the cache
// encodes nothing.
TEST_F(CookTest, TargetModeMeetsItsTargetAndTheChosenSettingsReproduceTheAsset) {
  const fs::path scene = write_scene(dir_ / "in");
  CookSettings base = small_settings(scene, dir_ / "base");
  base.methods = {Method::ceob, Method::cpca};
  const CookReport full = cook_scene(base); // epsilon = 0 and t = 6: the most each method keeps
  // Targets both methods can meet by giving something up: 6 dB below the Floor's lower PSNR, one
  // byte under the Box's smaller encoding.
  const auto& floor = full.objects[0].encodings;
  const auto& box = full.objects[1].encodings;
  const double goal = std::min(floor[0].rgb.psnr_eq5, floor[1].rgb.psnr_eq5) - 6.0;
  const std::size_t budget = std::min(box[0].total_bytes(), box[1].total_bytes()) - 1;

  CookSettings s = base;
  s.output_dir = dir_ / "target";
  s.cache_dir = dir_ / "cache";
  s.target = QualityTarget{QualityTarget::Kind::psnr, goal};
  s.objects["Box"].target = QualityTarget{QualityTarget::Kind::bytes, static_cast<double>(budget)};
  const CookReport r = cook_scene(s);
  for (std::size_t o = 0; o < 2; ++o)
    for (std::size_t m = 0; m < 2; ++m) {
      const auto& e = r.objects[o].encodings[m];
      const auto& f = full.objects[o].encodings[m];
      ASSERT_TRUE(e.target) << o << " " << m;
      EXPECT_TRUE(e.target->met) << r.objects[o].name << " " << method_name(e.method);
      EXPECT_GE(e.target->trials.size(), 2u);
      if (o == 0) {
        EXPECT_GE(e.rgb.psnr_eq5, goal);
      } else {
        EXPECT_LE(static_cast<double>(e.total_bytes()), e.target->asked.value);
      }
      // The search traded quality it did not need for bytes.
      EXPECT_LT(e.total_bytes(), f.total_bytes()) << r.objects[o].name << " " << method_name(e.method);
      if (e.method == Method::ceob) {
        EXPECT_GT(e.epsilon, 0.0);
        EXPECT_EQ(e.sparsity, f.sparsity); // t stays the cap
        EXPECT_LE(f.mean_coefficients[0], f.sparsity[0]);
        EXPECT_LT(e.mean_coefficients[0], f.mean_coefficients[0]); // epsilon lets HRDFs stop early
      } else {
        EXPECT_LT(e.sparsity[0], f.sparsity[0]);
      }
    }
  EXPECT_NE(cook_report_json(r).find("\"target\""), std::string::npos);
  EXPECT_NE(cook_report_json(r).find("\"mean_t\""), std::string::npos);

  // The chosen values, given explicitly, cook the same bytes.
  CookSettings pinned = base;
  pinned.output_dir = dir_ / "pinned";
  for (std::size_t m = 0; m < 2; ++m) {
    pinned.methods = {base.methods[m]};
    pinned.output_dir = dir_ / fmt::format("pinned_{}", m);
    for (std::size_t o = 0; o < 2; ++o) {
      const auto& e = r.objects[o].encodings[m];
      ObjectOverrides& ov = pinned.objects[r.objects[o].name];
      ov.epsilon = e.epsilon;
      ov.sparsity = e.sparsity;
    }
    cook_scene(pinned);
    // The multi-method asset and a single-method one hold the same objects: compare decoded bytes.
    const Result<SlfAsset> a = load_asset(dir_ / "target" / fmt::format("scene.{}.slf", method_name(base.methods[m])));
    const Result<SlfAsset> b = load_asset(pinned.output_dir / "scene.slf");
    ASSERT_TRUE(a.ok() && b.ok());
    for (std::size_t o = 0; o < 2; ++o)
      for (int p = 0; p < 3; ++p) {
        EXPECT_EQ(a.value().objects[o].planes[p].encoded.coefficients, b.value().objects[o].planes[p].encoded.coefficients);
        EXPECT_EQ(a.value().objects[o].planes[p].encoded.dictionary, b.value().objects[o].planes[p].encoded.dictionary);
      }
  }

  // The same target again: every trial comes from the encoding cache, and the same choice.
  CookSettings again = s;
  again.output_dir = dir_ / "again";
  const CookReport r2 = cook_scene(again);
  EXPECT_EQ(r2.encodes, 0u);
  EXPECT_EQ(bytes_of(dir_ / "target" / "scene.ceob.slf"), bytes_of(dir_ / "again" / "scene.ceob.slf"));

  // An object's own error opts it out of the scene's target: it keeps that epsilon.
  CookSettings own = base;
  own.methods = {Method::ceob};
  own.output_dir = dir_ / "own";
  own.target = QualityTarget{QualityTarget::Kind::psnr, goal};
  own.objects["Box"].epsilon = 0.0;
  const CookReport ro = cook_scene(own);
  EXPECT_TRUE(ro.objects[0].encodings[0].target);
  EXPECT_FALSE(ro.objects[1].encodings[0].target);
  EXPECT_EQ(ro.objects[1].encodings[0].epsilon, 0.0);

  // An unreachable target cooks the closest trial and warns.
  CookSettings far = base;
  far.methods = {Method::cpca};
  far.output_dir = dir_ / "far";
  far.target = QualityTarget{QualityTarget::Kind::psnr, kMaxTargetPsnr};
  const CookReport rf = cook_scene(far);
  EXPECT_FALSE(rf.objects[0].encodings[0].target->met);
  EXPECT_EQ(rf.objects[0].encodings[0].sparsity, full.objects[0].encodings[1].sparsity);
  EXPECT_TRUE(std::any_of(rf.warnings.begin(), rf.warnings.end(),
                          [](const std::string& w) { return w.find("not reached") != std::string::npos; }));

  // Out-of-range targets are refused with their key.
  CookSettings bad = base;
  bad.target = QualityTarget{QualityTarget::Kind::psnr, -3.0};
  try {
    cook_scene(bad);
    ADD_FAILURE() << "a negative target PSNR was accepted";
  } catch (const CookError& e) {
    EXPECT_EQ(e.where(), "target_psnr");
  }
  bad.target.reset();
  bad.objects["Floor"].target = QualityTarget{QualityTarget::Kind::bytes, 0.5};
  try {
    cook_scene(bad);
    ADD_FAILURE() << "a budget of half a byte was accepted";
  } catch (const CookError& e) {
    EXPECT_EQ(e.where(), "objects.Floor.budget");
  }
}

// An object's own method: every asset of the cook holds that object in it, encoded once; the
// other objects follow the asset's method.
TEST_F(CookTest, AnObjectsOwnMethodAppliesInEveryAsset) {
  const fs::path scene = write_scene(dir_ / "in");
  CookSettings s = small_settings(scene, dir_ / "out");
  s.methods = {Method::ceob, Method::sh};
  s.objects["Box"].method = Method::cpca;
  const CookReport r = cook_scene(s);
  EXPECT_EQ(r.encodes, 3u); // Floor CEOB, Floor SH, Box CPCA once
  ASSERT_EQ(r.objects.size(), 2u);
  ASSERT_EQ(r.objects[1].encodings.size(), 2u);
  EXPECT_EQ(r.objects[0].encodings[0].method, Method::ceob);
  EXPECT_EQ(r.objects[0].encodings[1].method, Method::sh);
  for (const auto& e : r.objects[1].encodings) EXPECT_EQ(e.method, Method::cpca);
  EXPECT_EQ(r.objects[1].encodings[0].total_bytes(), r.objects[1].encodings[1].total_bytes());
  for (const char* f : {"scene.ceob.slf", "scene.sh.slf"}) {
    EXPECT_TRUE(validate_file(dir_ / "out" / f).empty()) << f;
    const Result<SlfAsset> a = load_asset(dir_ / "out" / f);
    ASSERT_TRUE(a.ok()) << f;
    EXPECT_EQ(a.value().objects[1].planes[0].encoded.method, Method::cpca) << f;
    EXPECT_NE(a.value().objects[0].planes[0].encoded.method, Method::cpca) << f;
  }
  // The same object, cooked on its own as CPCA, has the same encoding.
  CookSettings alone = small_settings(scene, dir_ / "alone");
  alone.methods = {Method::cpca};
  cook_scene(alone);
  const Result<SlfAsset> a = load_asset(dir_ / "out" / "scene.ceob.slf");
  const Result<SlfAsset> b = load_asset(dir_ / "alone" / "scene.slf");
  ASSERT_TRUE(a.ok() && b.ok());
  for (int p = 0; p < 3; ++p)
    EXPECT_EQ(a.value().objects[1].planes[p].encoded.coefficients, b.value().objects[1].planes[p].encoded.coefficients);
}

TEST_F(CookTest, CookedGltfReferencesTheAssetAndKeepsTheInput) {
  const fs::path scene = write_scene(dir_ / "in");
  CookSettings s = small_settings(scene, dir_ / "out");
  const CookReport report = cook_scene(s);
  const json in = json::parse(bytes_of(scene));
  const json out = json::parse(bytes_of(dir_ / "out" / "scene.gltf"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "scene.slf"));
  EXPECT_EQ(bytes_of(dir_ / "out" / "scene.bin"), bytes_of(dir_ / "in" / "scene.bin")); // the buffer came along
  ASSERT_TRUE(out["extensionsUsed"].is_array());
  EXPECT_NE(std::find(out["extensionsUsed"].begin(), out["extensionsUsed"].end(), "SLFKIT_surface_light_field"),
            out["extensionsUsed"].end());
  EXPECT_NE(std::find(out["extensionsUsed"].begin(), out["extensionsUsed"].end(), "VENDOR_unknown_thing"),
            out["extensionsUsed"].end());
  EXPECT_FALSE(out.contains("extensionsRequired")); // ordinary viewers fall back to the material
  EXPECT_EQ(out["asset"]["extras"], in["asset"]["extras"]);
  EXPECT_EQ(out["nodes"][0]["extras"]["tag"], "keep-me");
  EXPECT_EQ(out["nodes"][1]["extensions"]["VENDOR_unknown_thing"]["answer"], 42);
  EXPECT_EQ(out["meshes"][1]["name"], "BoxMesh");
  EXPECT_EQ(out["materials"], in["materials"]);
  for (int mesh = 0; mesh < 2; ++mesh) {
    const json& ext = out["meshes"][mesh]["primitives"][0]["extensions"]["SLFKIT_surface_light_field"];
    EXPECT_EQ(ext["uri"], "scene.slf");
    EXPECT_EQ(ext["method"], "ceob");
    EXPECT_EQ(ext["lodLevels"], 3);
    ASSERT_EQ(ext["instances"].size(), 1u);
    EXPECT_EQ(ext["instances"][0]["node"], mesh);
    EXPECT_EQ(ext["instances"][0]["object"], mesh);
    EXPECT_EQ(ext["instances"][0]["part"], 0);
  }
  // The floor (NORMAL and UVs) carries the bake's tangents in a new buffer; the box (no NORMAL)
  // none (tests/cooker/cook/cooked_tangents_test.cpp has the rest).
  EXPECT_TRUE(out["meshes"][0]["primitives"][0]["attributes"].contains("TANGENT"));
  EXPECT_FALSE(out["meshes"][1]["primitives"][0]["attributes"].contains("TANGENT"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "scene.tangents.bin"));
  // Apart from the extension and the tangents, the document is the input's.
  json stripped = out;
  stripped["extensionsUsed"].erase(std::find(stripped["extensionsUsed"].begin(), stripped["extensionsUsed"].end(),
                                             "SLFKIT_surface_light_field"));
  for (json& mesh : stripped["meshes"]) mesh["primitives"][0].erase("extensions");
  stripped["meshes"][0]["primitives"][0]["attributes"].erase("TANGENT");
  for (const char* array : {"accessors", "bufferViews", "buffers"}) stripped[array].erase(stripped[array].size() - 1);
  EXPECT_EQ(stripped, in);
  // The depfile lists what the cook read.
  ASSERT_GE(report.dependencies.size(), 2u);
  EXPECT_EQ(report.dependencies[0], fs::canonical(scene));
  EXPECT_EQ(report.dependencies[1], fs::canonical(dir_ / "in" / "scene.bin"));
}

TEST_F(CookTest, FailuresAndCancelsLeaveExistingOutputsIntact) {
  const fs::path scene = write_scene(dir_ / "in");
  CookSettings s = small_settings(scene, dir_ / "out");
  cook_scene(s);
  const auto slf = bytes_of(dir_ / "out" / "scene.slf");
  const auto gltf = bytes_of(dir_ / "out" / "scene.gltf");

  CookSettings bad = s;
  bad.objects["NoSuchObject"].resolution = 8;
  try {
    cook_scene(bad);
    ADD_FAILURE() << "an override of a missing object was accepted";
  } catch (const CookError& e) {
    EXPECT_EQ(e.kind(), CookErrorKind::invalid_arguments);
    EXPECT_EQ(e.where(), "objects.NoSuchObject");
    EXPECT_NE(std::string(e.what()).find("'Floor'"), std::string::npos) << e.what(); // lists the real names
  }
  CookSettings range = s;
  (*range.sparsity)[1] = 0;
  EXPECT_THROW(cook_scene(range), CookError);

  // Cancel at each stage in turn, the write stage included: nothing changes, no temporaries stay.
  CookSettings changed = s;
  changed.sparsity = {4, 2, 2};
  for (const char* stop : {"bake", "cluster", "encode", "write"}) {
    // The first report that names an item: inside the first object's bake, before the first
    // plane of clustering and encoding, after the first staged file.
    std::size_t reports = 0;
    EXPECT_THROW(cook_scene(changed,
                            [&](const ProgressInfo& p) {
                              if (p.stage == stop && !p.item.empty()) ++reports;
                              return reports == 0;
                            }),
                 Cancelled)
        << stop;
    EXPECT_EQ(reports, 1u) << stop;
    EXPECT_EQ(bytes_of(dir_ / "out" / "scene.slf"), slf) << stop;
    EXPECT_EQ(bytes_of(dir_ / "out" / "scene.gltf"), gltf) << stop;
    for (const auto& e : fs::directory_iterator(dir_ / "out"))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }

  // A scene that fails to import is invalid input, naming the file.
  write_text(dir_ / "in" / "broken.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"buffers\": [{\"uri\": \"../../etc/passwd\", \"byteLength\": 4}]}");
  CookSettings broken = s;
  broken.scene = dir_ / "in" / "broken.gltf";
  try {
    cook_scene(broken);
    ADD_FAILURE() << "a hostile URI was accepted";
  } catch (const CookError& e) {
    EXPECT_EQ(e.kind(), CookErrorKind::invalid_input);
    EXPECT_EQ(e.file(), broken.scene.string());
    EXPECT_NE(std::string(e.what()).find("leaves the scene folder"), std::string::npos) << e.what();
  }

  // Cooking into the scene's own folder would overwrite the input: refused.
  CookSettings self = s;
  self.output_dir = dir_ / "in";
  EXPECT_THROW(cook_scene(self), CookError);
  EXPECT_TRUE(json::parse(bytes_of(scene)).contains("nodes"));
}

// The spill folders RawSlfStore makes in an output folder (raw_slf_store.h).
std::vector<fs::path> spill_folders(const fs::path& dir) {
  std::vector<fs::path> found;
  if (!fs::exists(dir)) return found;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(".slf-cook-spill-", 0) == 0) found.push_back(e.path());
  return found;
}

TEST_F(CookTest, ObjectsBeyondTheMemoryBudgetStreamFromDiskWithTheSameOutput) {
  const fs::path scene = write_scene(dir_ / "in");
  CookSettings a = small_settings(scene, dir_ / "a");
  a.methods = {Method::ceob, Method::cpca};
  const CookReport ra = cook_scene(a); // the default budget holds this scene
  EXPECT_EQ(ra.raw_on_disk, 0u);
  EXPECT_EQ(ra.raw_reads, 0u);

  // No budget, no cache: both objects spill, are read back once to cluster and once for their
  // two encodings, and the spill folder exists during the cook and is gone after it.
  CookSettings b = a;
  b.output_dir = dir_ / "b";
  b.memory_budget_mb = 0;
  std::size_t spilled_while_encoding = 0;
  const CookReport rb = cook_scene(b, [&](const ProgressInfo& p) {
    if (p.stage == "encode") spilled_while_encoding = std::max(spilled_while_encoding, spill_folders(b.output_dir).size());
    return true;
  });
  EXPECT_EQ(rb.raw_on_disk, 2u);
  EXPECT_EQ(rb.raw_reads, 4u);
  EXPECT_EQ(spilled_while_encoding, 1u);
  EXPECT_TRUE(spill_folders(b.output_dir).empty());
  for (const char* f : {"scene.ceob.slf", "scene.cpca.slf", "scene.ceob.gltf", "scene.bin"})
    EXPECT_EQ(bytes_of(dir_ / "a" / f), bytes_of(dir_ / "b" / f)) << f;
  EXPECT_EQ(json::parse(cook_report_json(rb))["work"]["raw_on_disk"], 2);

  // With a cache the objects stream from their cache entries: nothing is spilled.
  CookSettings c = b;
  c.output_dir = dir_ / "c";
  c.cache_dir = dir_ / "cache";
  std::size_t spills = 0;
  const auto count_spills = [&](const ProgressInfo&) {
    spills += spill_folders(c.output_dir).size();
    return true;
  };
  const CookReport rc = cook_scene(c, count_spills);
  EXPECT_EQ(rc.raw_on_disk, 2u);
  EXPECT_EQ(spills, 0u);
  for (const char* f : {"scene.ceob.slf", "scene.cpca.slf"}) EXPECT_EQ(bytes_of(dir_ / "a" / f), bytes_of(dir_ / "c" / f)) << f;

  // A cancel removes the spill folder too, and the output folder the spill made.
  CookSettings d = b;
  d.output_dir = dir_ / "d";
  bool spilled = false;
  EXPECT_THROW(cook_scene(d,
                          [&](const ProgressInfo& p) {
                            spilled = spilled || !spill_folders(d.output_dir).empty();
                            return p.stage != "encode";
                          }),
               Cancelled);
  EXPECT_TRUE(spilled);
  EXPECT_FALSE(fs::exists(d.output_dir));

  // A failure removes the spill folder and every output folder the spill made: a spill file
  // deleted while the cook runs is an I/O error naming it.
  CookSettings f = b;
  f.output_dir = dir_ / "f" / "nested";
  try {
    cook_scene(f, [&](const ProgressInfo& p) {
      if (p.stage == "cluster")
        for (const fs::path& spill : spill_folders(f.output_dir))
          for (const auto& entry : fs::directory_iterator(spill)) fs::remove(entry.path());
      return true;
    });
    ADD_FAILURE() << "a deleted spill file went unnoticed";
  } catch (const CookError& error) {
    EXPECT_EQ(error.kind(), CookErrorKind::io);
    EXPECT_NE(error.file().find(".slf-cook-spill-"), std::string::npos) << error.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "f")) << "the folders the spill made stayed";

  // A cache entry deleted while the cook runs (after its bake stage) is an I/O error naming the
  // entry and the object, and leaves the outputs as they were.
  CookSettings e = c;
  e.sparsity = {4, 2, 2}; // new encodings: the objects must be read back
  const auto slf_before = bytes_of(c.output_dir / "scene.ceob.slf");
  try {
    cook_scene(e, [&](const ProgressInfo& p) {
      if (p.stage == "cluster")
        for (const auto& entry : fs::directory_iterator(e.cache_dir))
          if (entry.path().extension() == ".rawslf") fs::remove(entry.path());
      return true;
    });
    ADD_FAILURE() << "a deleted cache entry went unnoticed";
  } catch (const CookError& error) {
    EXPECT_EQ(error.kind(), CookErrorKind::io);
    EXPECT_EQ(fs::path(error.file()).extension(), ".rawslf") << error.what();
    EXPECT_NE(error.where().find("object '"), std::string::npos) << error.what();
    EXPECT_NE(error.what_only().find("reading the object's baked data back failed"), std::string::npos) << error.what();
  }
  EXPECT_EQ(bytes_of(c.output_dir / "scene.ceob.slf"), slf_before);

  // The budget is a setting like the others: checked, read from a config.
  CookSettings huge = a;
  huge.memory_budget_mb = kMaxMemoryBudgetMb + 1;
  EXPECT_THROW(check_cook_values(huge), CookError);
}

// CEOB's annealed pairs persist in the cache folder (ceob.h): a later cook (another process:
// the memory memo cleared) that changes only epsilon anneals nothing, and gives the bytes a cook
// without any cache gives.
TEST_F(CookTest, CeobAnnealingPersistsInTheCacheForLaterCooks) {
  const fs::path scene = write_scene(dir_ / "in");
  CookSettings a = small_settings(scene, dir_ / "a");
  a.cache_dir = dir_ / "cache";
  clear_ceob_memo();
  const CookReport ra = cook_scene(a);
  EXPECT_GT(ra.ceob_anneals, 0u);
  EXPECT_EQ(ra.ceob_anneal_disk_hits, 0u);

  clear_ceob_memo();
  CookSettings b = a;
  b.output_dir = dir_ / "b";
  b.epsilon = 0.01;
  const CookReport rb = cook_scene(b);
  EXPECT_EQ(rb.ceob_anneals, 0u);
  EXPECT_EQ(rb.ceob_anneal_disk_hits, ra.ceob_anneals);
  EXPECT_EQ(json::parse(cook_report_json(rb))["work"]["ceob_anneal_disk_hits"], ra.ceob_anneals);

  clear_ceob_memo();
  CookSettings c = b;
  c.output_dir = dir_ / "c";
  c.cache_dir.clear();
  const CookReport rc = cook_scene(c);
  EXPECT_EQ(rc.ceob_anneals, ra.ceob_anneals);
  EXPECT_EQ(bytes_of(dir_ / "b" / "scene.slf"), bytes_of(dir_ / "c" / "scene.slf"));
}

TEST_F(CookTest, ACacheLimitRemovesTheLeastRecentlyUsedEntriesButNeverThisCooksOwn) {
  const fs::path scene = write_scene(dir_ / "in");
  CookSettings s = small_settings(scene, dir_ / "out");
  s.methods = {Method::cpca};
  s.cache_dir = dir_ / "cache";
  const CookReport first = cook_scene(s); // no limit: nothing removed, the size reported
  EXPECT_EQ(first.cache_pruned_entries, 0u);
  EXPECT_GT(first.cache_entries, 0u);
  EXPECT_GT(first.cache_bytes, 0u);

  // Entries of other scenes, last used long ago, and a file of the user's: 2 MiB in all.
  const auto aged = [&](const std::string& name, std::size_t bytes, std::chrono::hours age) {
    const fs::path p = s.cache_dir / name;
    std::ofstream(p, std::ios::binary) << std::string(bytes, 'x');
    fs::last_write_time(p, fs::file_time_type::clock::now() - age);
    return p;
  };
  const fs::path stale_raw = aged("00000000000000000000000000000001.rawslf", 1 << 20, std::chrono::hours(240));
  const fs::path stale_enc = aged("00000000000000000000000000000002.enc.slf", 1 << 20, std::chrono::hours(120));
  const fs::path mine = aged("keep-me.txt", 3 << 20, std::chrono::hours(500));
  // This cook's own entries are older than an hour too; the two stale ones, older still, go first
  // and are enough to get under the limit.
  for (const auto& e : fs::directory_iterator(s.cache_dir))
    if (e.path() != stale_raw && e.path() != stale_enc && e.path() != mine)
      fs::last_write_time(e.path(), fs::file_time_type::clock::now() - std::chrono::hours(48));

  s.cache_limit_mb = 1;
  const CookReport second = cook_scene(s);
  EXPECT_EQ(second.bakes, 0u);
  EXPECT_EQ(second.encodes, 0u);
  EXPECT_EQ(second.cache_pruned_entries, 2u);
  EXPECT_EQ(second.cache_pruned_bytes, 2u << 20);
  EXPECT_EQ(second.cache_entries, first.cache_entries);
  EXPECT_EQ(second.cache_bytes, first.cache_bytes);
  EXPECT_FALSE(fs::exists(stale_raw));
  EXPECT_FALSE(fs::exists(stale_enc));
  EXPECT_TRUE(fs::exists(mine));
  const json j = json::parse(cook_report_json(second));
  EXPECT_EQ(j["work"]["cache_pruned_entries"], 2);
  EXPECT_EQ(j["work"]["cache_bytes"], first.cache_bytes);

  // Over the limit with what no cook may lose: the entries this cook used (its encodings and
  // RawSlfs; not its clusters, which a cook that hits every encoding does not read) and one
  // another cook used minutes ago (perhaps still running). The rest goes, and the report says
  // the folder is still over its limit.
  const auto count = [&](const std::string& suffix) {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(s.cache_dir)) n += e.path().string().ends_with(suffix);
    return n;
  };
  const std::size_t encodings = count(".enc.slf"), raws = count(".rawslf"), clusters = count(".clusters");
  ASSERT_GT(clusters, 0u);
  for (const auto& e : fs::directory_iterator(s.cache_dir))
    if (e.path() != mine) fs::last_write_time(e.path(), fs::file_time_type::clock::now() - std::chrono::hours(48));
  const fs::path bulky = aged("00000000000000000000000000000003.rawslf", 2 << 20, std::chrono::hours(0));
  const CookReport third = cook_scene(s);
  EXPECT_TRUE(fs::exists(bulky));
  EXPECT_EQ(third.cache_pruned_entries, clusters);
  EXPECT_EQ(count(".enc.slf"), encodings);
  EXPECT_EQ(count(".rawslf"), raws + 1);
  EXPECT_EQ(count(".clusters"), 0u);
  ASSERT_FALSE(third.warnings.empty());
  EXPECT_NE(third.warnings.back().find("over its limit of 1 MiB"), std::string::npos) << third.warnings.back();
  const CookReport again = cook_scene(s);
  EXPECT_EQ(again.encodes, 0u); // nothing this cook used was removed
}

TEST(CookSettingsCheck, ACacheLimitNeedsACacheFolder) {
  CookSettings s;
  s.scene = "scene.gltf";
  s.output_dir = "out";
  s.methods = {Method::sh};
  s.cache_limit_mb = 64;
  try {
    check_cook_settings(s);
    FAIL() << "accepted a cache limit without a cache folder";
  } catch (const CookError& e) {
    EXPECT_EQ(e.where(), "cache_limit_mb");
    EXPECT_NE(std::string(e.what()).find("needs a cache folder"), std::string::npos) << e.what();
  }
  s.cache_dir = "cache";
  EXPECT_NO_THROW(check_cook_settings(s));
}

TEST(CookDepfile, EscapesLikeMake) {
  EXPECT_EQ(make_depfile("out/a b.slf", {"/x/scene.gltf", "/x/my $dir/t#1.png"}),
            "out/a\\ b.slf: \\\n  /x/scene.gltf \\\n  /x/my\\ $$dir/t\\#1.png\n");
}

} // namespace
} // namespace slf::cook
