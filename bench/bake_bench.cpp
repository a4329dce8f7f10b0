// SPDX-License-Identifier: Apache-2.0
// slf-bake-bench: the bake's performance goals as one table measured in one run (issue 3,
// "Benchmark"; never a timed test):
//   (a) rays per second of the bake (BakeStats' counts of EmbreeScene::intersect / ::occluded
//       over the bake's wall time, fastest of 3 identical runs) against bare rtcIntersect1 /
//       rtcOccluded1 on the same BVH for the same rays: each bake's queries are recorded
//       (EmbreeScene::record_rays) and replayed in order with their own origins, directions,
//       ranges and query types ("/replay", the same scene and ray mix); for comparison also
//       against the throughput of random rays (origins uniform in the scene's bounds,
//       directions uniform on the sphere, unbounded) for the same intersect/occluded counts
//       ("/random"), on the same number of threads;
//   (b) bake time of shared_incident against per_direction at equal RMSE(Y) to a high-sample
//       per_direction reference: per_direction is run at several path counts, its
//       (log RMSE, log time) curve interpolated (or extrapolated with its least-squares
//       power law, marked '*') at each shared_incident setting's RMSE, and the ratio of the
//       two times printed.
// Scenes: the Figure 4 scene (fig4_scene.h: a unit sphere with the coupled glossy BRDF under
// three small sphere lights, built here as a Scene: the sphere is a UV-sphere mesh) and the
// Duck glTF sample (4212 triangles, as imported: its textured material and the default white
// sky). Absolute times drift on a shared machine; the ratios are the result.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "slf/cook/eval/fig4_scene.h"
#include "slf/cook/import/gltf_import.h"
#include "slf/cook/common/random.h"
#include "slf/cook/bake/slf_bake.h"

namespace {

using namespace slf;
using namespace slf::cook;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Rig {
  explicit Rig(Scene s) : scene(std::move(s)), geometry(scene), lights(geometry) {}
  Scene scene;
  EmbreeScene geometry;
  Lights lights;
};

// The Figure 4 scene as a Scene: a UV sphere (rings x segments quads, smooth normals) with
// the glTF material that evaluate_material turns into fig4::glossy_brdf (coupled diffuse with
// rho_d = albedo and R_s = F0 = 0.04 from ior 1.5, white Schlick GGX; bsdf_test.cpp checks the
// equality), and the three sphere lights with their radiance (intensity = L pi r^2).
Scene fig4_scene(double alpha, int rings, int segments) {
  const fig4::Fig4Scene f = fig4::make_fig4_scene(alpha);
  Scene s;
  Material m;
  m.name = "fig4 glossy";
  m.base_color_factor = glm::vec4(glm::vec3(f.material.albedo), 1.0f);
  m.metallic_factor = 0.0f;
  m.roughness_factor = static_cast<float>(std::sqrt(f.material.alpha));
  m.specular_factor = 1.0f;
  m.ior = 1.5f; // ((1.5 - 1) / (1.5 + 1))^2 = 0.04 = f.material.f0
  s.materials.push_back(m);
  Primitive p;
  p.name = "sphere primitive 0";
  p.material = 0;
  constexpr double kPi = std::numbers::pi;
  for (int r = 0; r <= rings; ++r)
    for (int g = 0; g <= segments; ++g) {
      const double theta = kPi * r / rings, phi = 2.0 * kPi * g / segments;
      const glm::vec3 n(static_cast<float>(std::sin(theta) * std::cos(phi)), static_cast<float>(std::cos(theta)),
                        static_cast<float>(-std::sin(theta) * std::sin(phi)));
      p.positions.push_back(n);
      p.normals.push_back(n);
      p.texcoord0.emplace_back(static_cast<float>(g) / static_cast<float>(segments),
                               static_cast<float>(r) / static_cast<float>(rings));
    }
  const auto at = [&](int r, int g) { return static_cast<std::uint32_t>(r * (segments + 1) + g); };
  for (int r = 0; r < rings; ++r)
    for (int g = 0; g < segments; ++g) {
      // Counter-clockwise seen from outside (normals point outwards).
      if (r > 0) p.indices.insert(p.indices.end(), {at(r, g), at(r + 1, g), at(r, g + 1)});
      if (r + 1 < rings) p.indices.insert(p.indices.end(), {at(r, g + 1), at(r + 1, g), at(r + 1, g + 1)});
    }
  Mesh mesh;
  mesh.name = "sphere";
  mesh.primitives.push_back(std::move(p));
  s.meshes.push_back(std::move(mesh));
  for (std::size_t i = 0; i < f.lights.size(); ++i) {
    const fig4::SphereLight& l = f.lights[i];
    const double peak = std::max(l.radiance.x, std::max(l.radiance.y, l.radiance.z));
    PunctualLight pl;
    pl.name = "fig4 light " + std::to_string(i);
    pl.type = LightType::point;
    pl.position = glm::vec3(l.centre);
    pl.radius = static_cast<float>(l.radius);
    pl.color = glm::vec3(l.radiance / peak);
    pl.intensity = static_cast<float>(peak * kPi * l.radius * l.radius);
    s.lights.push_back(pl);
  }
  return s;
}

// `count` sample points of mesh 0: the centroids of evenly spaced triangles of its primitives.
ObjectSamples spread_points(const Scene& s, int count) {
  ObjectSamples o;
  o.mesh = 0;
  o.name = s.meshes.at(0).name;
  o.kind = PlacementKind::vertex;
  std::size_t total = 0;
  for (const Primitive& p : s.meshes[0].primitives) total += p.triangle_count();
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(count), total);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t t = (2 * i + 1) * total / (2 * n);
    int prim = 0;
    while (t >= s.meshes[0].primitives[static_cast<std::size_t>(prim)].triangle_count())
      t -= s.meshes[0].primitives[static_cast<std::size_t>(prim++)].triangle_count();
    o.points.push_back({prim, static_cast<std::uint32_t>(t), glm::vec2(1.0f / 3.0f)});
  }
  return o;
}

struct Raw {
  double intersect_per_s = 0.0, occluded_per_s = 0.0;
};

// Raw Embree throughput on the scene's BVH: `count` random rays per query type, split into
// fixed chunks over `threads` workers (the ray set does not depend on the thread count).
Raw raw_embree(const EmbreeScene& g, std::size_t count, int threads) {
  auto* scene = static_cast<RTCScene>(g.native_scene());
  const glm::vec3 lo = g.bounds_lo(), hi = g.bounds_hi();
  const glm::vec3 c = 0.5f * (lo + hi), half = 0.55f * (hi - lo);
  constexpr std::size_t kChunk = 1 << 14;
  const std::size_t chunks = (count + kChunk - 1) / kChunk;
  std::vector<RTCRay> rays(chunks * kChunk);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    Rng rng(derive_seed(7, i));
    const auto u = [&] { return static_cast<float>(rng.uniform()); };
    const glm::vec3 o = c + half * glm::vec3(2 * u() - 1, 2 * u() - 1, 2 * u() - 1);
    const float z = 2 * u() - 1, phi = 2 * std::numbers::pi_v<float> * u(), r = std::sqrt(std::max(0.0f, 1 - z * z));
    RTCRay& ray = rays[i];
    ray = {};
    ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
    ray.dir_x = r * std::cos(phi), ray.dir_y = r * std::sin(phi), ray.dir_z = z;
    ray.mask = 0xFFFFFFFFu;
  }
  tbb::task_arena arena(threads);
  Raw out;
  std::vector<unsigned> hits(chunks, 0);
  for (int pass = 0; pass < 2; ++pass) {
    const auto t0 = Clock::now();
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ch) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        unsigned h = 0;
        for (std::size_t i = ch * kChunk; i < (ch + 1) * kChunk; ++i) {
          if (pass == 0) {
            RTCRayHit rh{};
            rh.ray = rays[i];
            rh.ray.tnear = 0.0f;
            rh.ray.tfar = std::numeric_limits<float>::infinity();
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &ctx, &rh);
            h += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
          } else {
            RTCRay r = rays[i];
            r.tnear = 0.0f;
            r.tfar = std::numeric_limits<float>::infinity();
            rtcOccluded1(scene, &ctx, &r);
            h += r.tfar < 0.0f;
          }
        }
        hits[ch] = h;
      });
    });
    const double rate = static_cast<double>(rays.size()) / seconds_since(t0);
    (pass == 0 ? out.intersect_per_s : out.occluded_per_s) = rate;
  }
  return out;
}

// Raw Embree time for exactly the rays a bake traced (EmbreeScene::record_rays, recorded in
// the bake's order on one thread): each query replayed with its own origin, direction, tmin,
// tmax and type through bare rtcIntersect1 / rtcOccluded1 with the same incoherent context
// flag, in contiguous chunks over `threads` workers. Returns seconds (the best of 3 passes, as
// a raw rate should be).
double replay_seconds(const EmbreeScene& g, const std::vector<RecordedRay>& rays, int threads) {
  auto* scene = static_cast<RTCScene>(g.native_scene());
  constexpr std::size_t kChunk = 1 << 12;
  const std::size_t chunks = (rays.size() + kChunk - 1) / kChunk;
  tbb::task_arena arena(threads);
  std::vector<unsigned> hits(chunks, 0);
  double best = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 3; ++pass) {
    const auto t0 = Clock::now();
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ch) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
        unsigned h = 0;
        const std::size_t end = std::min(rays.size(), (ch + 1) * kChunk);
        for (std::size_t i = ch * kChunk; i < end; ++i) {
          const RecordedRay& q = rays[i];
          RTCRay r{};
          r.org_x = q.origin.x, r.org_y = q.origin.y, r.org_z = q.origin.z;
          r.dir_x = q.direction.x, r.dir_y = q.direction.y, r.dir_z = q.direction.z;
          r.tnear = q.tmin;
          r.tfar = q.tmax;
          r.mask = 0xFFFFFFFFu;
          if (q.occluded) {
            rtcOccluded1(scene, &ctx, &r);
            h += r.tfar < 0.0f;
          } else {
            RTCRayHit rh{};
            rh.ray = r;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &ctx, &rh);
            h += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
          }
        }
        hits[ch] = h;
      });
    });
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

double rmse(const RawSlf& a, const RawSlf& ref) {
  const auto& x = a.plane(PlaneId::y).values;
  const auto& y = ref.plane(PlaneId::y).values;
  double sum = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) sum += (static_cast<double>(x[i]) - y[i]) * (static_cast<double>(x[i]) - y[i]);
  return std::sqrt(sum / static_cast<double>(x.size()));
}

double mean_y(const RawSlf& a) {
  double sum = 0.0;
  for (float v : a.plane(PlaneId::y).values) sum += v;
  return sum / static_cast<double>(a.plane(PlaneId::y).values.size());
}

struct Run {
  std::string label;
  double seconds = 0.0, rmse = 0.0, mean = 0.0;
  double raw_seconds = 0.0; // the same rays replayed through bare Embree
  BakeStats stats;
};

Run run(const Rig& rig, const ObjectSamples& pts, const BakeParams& p, const RawSlf* ref, std::string label,
        bool replay = false) {
  Run r;
  r.label = std::move(label);
  // The fastest of three identical bakes (bit-identical results): the runs are milliseconds
  // long on a shared machine, where one run alone is mostly noise.
  RawSlf slf;
  r.seconds = std::numeric_limits<double>::infinity();
  for (int rep = 0; rep < 3; ++rep) {
    BakeStats stats;
    slf = bake_slf(rig.geometry, rig.lights, pts, p, {}, &stats);
    if (stats.seconds < r.seconds) r.seconds = stats.seconds, r.stats = stats;
  }
  r.mean = mean_y(slf);
  if (ref != nullptr) r.rmse = rmse(slf, *ref);
  if (replay) {
    // Record the same bake's rays (one thread: the points' order; the rays themselves do not
    // depend on the thread count) in an untimed run, then time them in bare Embree.
    std::vector<RecordedRay> rays;
    rays.reserve(r.stats.intersect_rays + r.stats.occluded_rays);
    BakeParams one = p;
    one.threads = 1;
    rig.geometry.record_rays(&rays);
    (void)bake_slf(rig.geometry, rig.lights, pts, one);
    rig.geometry.record_rays(nullptr);
    r.raw_seconds = replay_seconds(rig.geometry, rays, p.threads);
  }
  return r;
}

// per_direction time at RMSE e: piecewise log-log interpolation between the measured points,
// or the least-squares power law t = a e^b outside their range (extrapolated = true).
double per_direction_time_at(const std::vector<Run>& pd, double e, bool& extrapolated) {
  std::vector<std::pair<double, double>> pts; // (log rmse, log time), rmse descending
  for (const Run& r : pd) pts.emplace_back(std::log(r.rmse), std::log(r.seconds));
  std::sort(pts.begin(), pts.end());
  const double le = std::log(e);
  extrapolated = le < pts.front().first || le > pts.back().first;
  if (!extrapolated)
    for (std::size_t i = 0; i + 1 < pts.size(); ++i)
      if (le >= pts[i].first && le <= pts[i + 1].first) {
        const double f = (le - pts[i].first) / std::max(pts[i + 1].first - pts[i].first, 1e-12);
        return std::exp(pts[i].second + f * (pts[i + 1].second - pts[i].second));
      }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : pts) sx += x, sy += y, sxx += x * x, sxy += x * y;
  const double n = static_cast<double>(pts.size());
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
  return std::exp(a + b * le);
}

struct Options {
  int threads = 2;
  int points = 16;
  int strata = 2;
  int ref_paths = 256;
  int ref_strata = 4;
  std::size_t raw_rays = 1 << 21;
  double alpha = 0.05;
  std::string duck = SLF_DUCK_GLTF; // the sample in tests/data/gltf-samples
  bool skip_duck = false;
  std::string only; // "per_direction" or "shared_incident": only those runs, no reference (profiling)
};

void bench_scene(const std::string& name, const Rig& rig, const Options& o) {
  const ObjectSamples pts = spread_points(rig.scene, o.points);
  std::size_t tris = 0;
  for (const Mesh& m : rig.scene.meshes)
    for (const Primitive& p : m.primitives) tris += p.triangle_count();
  fmt::print("\n== {}: {} triangles, {} sphere/punctual lights, {} area lights, environment {}; {} points, "
             "32x16 cells, {}x{} strata per cell, {} threads\n",
             name, tris, rig.scene.lights.size(), rig.scene.area_lights.size(),
             rig.scene.environment.kind == Environment::Kind::none ? "none" : "yes", pts.points.size(), o.strata,
             o.strata, o.threads);

  BakeParams base;
  base.cell_strata = o.strata;
  base.threads = o.threads;
  if (!o.only.empty()) {
    // Profiling: the settings of one mode back to back, nothing else.
    const auto t = Clock::now();
    for (int rep = 0; rep < 4; ++rep) {
      if (o.only == "per_direction")
        for (int paths : {1, 2, 4, 8, 16}) {
          BakeParams p = base;
          p.mode = BakeMode::per_direction;
          p.direction_paths = paths;
          run(rig, pts, p, nullptr, "");
        }
      else
        for (const auto& [n, g] : {std::pair{64, 1}, {256, 1}, {256, 4}}) {
          BakeParams p = base;
          p.incident_samples = n;
          p.guided_samples = g;
          run(rig, pts, p, nullptr, "");
        }
    }
    fmt::print("{}: {:.2f} s\n", o.only, seconds_since(t));
    return;
  }
  BakeParams ref_p = base;
  ref_p.mode = BakeMode::per_direction;
  ref_p.cell_strata = o.ref_strata;
  ref_p.direction_paths = o.ref_paths;
  ref_p.seed = 12345;
  const auto t_ref = Clock::now();
  const RawSlf ref = bake_slf(rig.geometry, rig.lights, pts, ref_p);
  fmt::print("reference: per_direction {}x{} strata x {} paths per cell: {:.1f} s, mean(Y) {:.5f}\n", o.ref_strata,
             o.ref_strata, o.ref_paths, seconds_since(t_ref), mean_y(ref));

  std::vector<Run> pd, si;
  for (int paths : {1, 2, 4, 8, 16}) {
    BakeParams p = base;
    p.mode = BakeMode::per_direction;
    p.direction_paths = paths;
    pd.push_back(run(rig, pts, p, &ref, fmt::format("per_direction paths {}", paths), true));
  }
  const std::vector<std::pair<int, int>> shared{{64, 1}, {256, 1}, {256, 4}, {1024, 4}, {1024, 16}};
  for (const auto& [n, g] : shared) {
    BakeParams p = base;
    p.incident_samples = n;
    p.guided_samples = g;
    si.push_back(run(rig, pts, p, &ref, fmt::format("shared_incident N {} guided {}", n, g), true));
  }

  const Raw raw = raw_embree(rig.geometry, o.raw_rays, o.threads);
  fmt::print("raw Embree, random rays, {} threads: rtcIntersect1 {:.2f} Mrays/s, rtcOccluded1 {:.2f} Mrays/s\n",
             o.threads, raw.intersect_per_s * 1e-6, raw.occluded_per_s * 1e-6);
  fmt::print("{:<34} {:>8} {:>9} {:>9} {:>10} {:>9} {:>10} {:>10} {:>12}\n", "setting", "time s", "RMSE(Y)",
             "mean(Y)", "Mrays", "Mrays/s", "/replay", "/random", "PD time/SI");
  for (const auto* list : {&pd, &si})
    for (const Run& r : *list) {
      const double rays = static_cast<double>(r.stats.intersect_rays + r.stats.occluded_rays);
      // The raw rate of the same mix of query types: total time = I / r_i + O / r_o.
      const double raw_time = static_cast<double>(r.stats.intersect_rays) / raw.intersect_per_s +
                              static_cast<double>(r.stats.occluded_rays) / raw.occluded_per_s;
      std::string ratio = "";
      if (list == &si) {
        bool extra = false;
        const double t = per_direction_time_at(pd, r.rmse, extra);
        ratio = fmt::format("{:.2f}{}", t / r.seconds, extra ? "*" : "");
      }
      fmt::print("{:<34} {:>8.3f} {:>9.5f} {:>9.5f} {:>10.2f} {:>9.2f} {:>10.3f} {:>10.3f} {:>12}\n", r.label, r.seconds,
                 r.rmse, r.mean, rays * 1e-6, rays / r.seconds * 1e-6, r.raw_seconds / r.seconds, raw_time / r.seconds,
                 ratio);
    }
  fmt::print("(/replay: the bake's rays/s over bare Embree's for exactly the bake's rays (recorded, replayed in\n"
             " order through rtcIntersect1/rtcOccluded1), i.e. the share of the bake's wall time that its rays take\n"
             " in Embree alone; /random: the same against the random-ray rates above for the same intersect/occluded\n"
             " counts; PD time/SI: per_direction's time interpolated at that RMSE over shared_incident's time,\n"
             " * = extrapolated)\n");
}

} // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"slf-bake-bench: bake rays/s against raw Embree, and shared_incident vs per_direction at equal RMSE"};
  app.add_option("--threads", o.threads, "Worker threads for every bake and the raw rays")->check(CLI::Range(1, 256));
  app.add_option("--points", o.points, "Sample points per scene")->check(CLI::Range(1, 100000));
  app.add_option("--strata", o.strata, "Strata per cell side of the measured bakes")->check(CLI::Range(1, 16));
  app.add_option("--ref-paths", o.ref_paths, "Reference paths per stratum")->check(CLI::Range(1, 1 << 20));
  app.add_option("--ref-strata", o.ref_strata, "Reference strata per cell side")->check(CLI::Range(1, 32));
  app.add_option("--raw-rays", o.raw_rays, "Random rays per query type for the raw Embree rate");
  app.add_option("--alpha", o.alpha, "GGX alpha of the Figure 4 sphere")->check(CLI::Range(0.001, 1.0));
  app.add_option("--duck", o.duck, "The heavier glTF sample");
  app.add_flag("--skip-duck", o.skip_duck, "Only the Figure 4 scene");
  app.add_option("--only", o.only, "Profiling: run only this mode's settings (4 times), no reference or table")
      ->check(CLI::IsMember({"per_direction", "shared_incident"}));
  CLI11_PARSE(app, argc, argv);

  const auto t0 = Clock::now();
  {
    const Rig fig4(fig4_scene(o.alpha, 48, 96));
    bench_scene(fmt::format("Figure 4 sphere, alpha {}", o.alpha), fig4, o);
  }
  if (!o.skip_duck) {
    const Rig duck(import_gltf(o.duck));
    bench_scene("Duck (glTF sample, as imported)", duck, o);
  }
  fmt::print("\ntotal {:.1f} s\n", seconds_since(t0));
  return 0;
}
