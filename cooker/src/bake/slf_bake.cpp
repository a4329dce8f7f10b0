// SPDX-License-Identifier: Apache-2.0
// The SLF bake's driver: parameter checks, the parallel loop over sample points (oneTBB, one
// Rng stream per point), progress and cancellation, YCbCr conversion and Eq. 5's peak. The
// estimators are in point_estimators.cpp.
#include "slf/cook/bake/slf_bake.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "point_estimators.h"
#include "slf/math/ycbcr.h"

namespace slf::cook {
namespace {

void check_params(const BakeParams& p) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("bake_slf: " + what); };
  if (p.m1 < 1 || p.m2 < 1) fail("m1 and m2 must be >= 1");
  if (p.cell_strata < 1) fail("cell_strata must be >= 1");
  if (p.direction_paths < 1) fail("direction_paths must be >= 1");
  if (p.incident_samples < 1) fail("incident_samples must be >= 1");
  if (!(p.light_fraction >= 0.0f && p.light_fraction <= 1.0f)) fail("light_fraction must be in [0, 1]");
  if (p.guided_samples < 0) fail("guided_samples must be >= 0");
  if (p.light_fraction >= 1.0f && p.guided_samples == 0)
    fail("light_fraction 1 needs guided_samples >= 1 (light samples alone miss indirect light)");
  if (p.max_bounces < 0) fail("max_bounces must be >= 0");
  if (p.threads < 0) fail("threads must be >= 0");
}

void check_points(const Scene& scene, const ObjectSamples& samples) {
  if (samples.mesh < 0 || static_cast<std::size_t>(samples.mesh) >= scene.meshes.size())
    throw std::invalid_argument("bake_slf: object '" + samples.name + "': mesh " + std::to_string(samples.mesh) +
                                " is not in the scene");
  const Mesh& mesh = scene.meshes[static_cast<std::size_t>(samples.mesh)];
  for (std::size_t i = 0; i < samples.points.size(); ++i) {
    const SamplePoint& sp = samples.points[i];
    const auto fail = [&](const std::string& what) {
      throw std::invalid_argument("bake_slf: object '" + samples.name + "' point " + std::to_string(i) + ": " + what);
    };
    if (sp.primitive < 0 || static_cast<std::size_t>(sp.primitive) >= mesh.primitives.size())
      fail("primitive " + std::to_string(sp.primitive) + " is not in the mesh");
    if (sp.triangle >= mesh.primitives[static_cast<std::size_t>(sp.primitive)].triangle_count())
      fail("triangle " + std::to_string(sp.triangle) + " is not in the primitive");
    const glm::vec2 b = sp.barycentric;
    if (!(b.x >= 0.0f && b.y >= 0.0f && b.x + b.y <= 1.0f + 1e-5f)) fail("barycentric outside the triangle");
  }
}

// The brightest texel luminance of an emissive texture (1 without one: the factor applies).
float max_texture_luminance(const Scene& scene, const TextureRef& ref) {
  if (!ref.present()) return 1.0f;
  const Image& img = scene.images.at(static_cast<std::size_t>(ref.image));
  float best = 0.0f;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) best = std::max(best, luminance(Spectrum(img.fetch(x, y, ref.srgb))));
  return best;
}

} // namespace

float light_peak_luminance(const Scene& scene) {
  float peak = 0.0f;
  for (const PunctualLight& l : scene.lights)
    if (l.type == LightType::point && l.radius > 0.0f)
      peak = std::max(peak, luminance(l.color) * l.intensity / (std::numbers::pi_v<float> * l.radius * l.radius));
  for (const AreaLight& a : scene.area_lights) {
    const Primitive& prim =
        scene.meshes.at(static_cast<std::size_t>(a.mesh)).primitives.at(static_cast<std::size_t>(a.primitive));
    const Material& m = scene.materials.at(static_cast<std::size_t>(prim.material));
    peak = std::max(peak, luminance(m.emission()) * max_texture_luminance(scene, m.emissive_texture));
  }
  const Environment& env = scene.environment;
  if (env.kind == Environment::Kind::constant) peak = std::max(peak, luminance(env.color));
  if (env.kind == Environment::Kind::lat_long)
    for (std::size_t t = 0; t + 2 < env.rgb.size(); t += 3)
      peak = std::max(peak, luminance(env.color * Spectrum(env.rgb[t], env.rgb[t + 1], env.rgb[t + 2])));
  return peak;
}

RawSlf bake_slf(const EmbreeScene& geometry, const Lights& lights, const ObjectSamples& samples,
                const BakeParams& params, const Progress& progress, BakeStats* stats) {
  check_params(params);
  const Scene& scene = geometry.scene();
  check_points(scene, samples);

  const std::size_t n = samples.points.size();
  RawSlf slf = make_raw_slf(n, params.m1, params.m2);
  slf.name = samples.name;

  // Paths from the sample point have max_bounces reflections; paths from the surface an
  // incident ray hits one fewer (their first reflection is the second of the whole path), and
  // Russian roulette starts at the same reflection of the whole path.
  const PathTracerSettings outer_settings{params.max_bounces, 3};
  const PathTracerSettings inner_settings{std::max(params.max_bounces - 1, 0), 2};
  const PathTracer tracer(geometry, lights, outer_settings);
  const PathTracer inner(geometry, lights, inner_settings);
  const detail::PointBakeContext ctx{&geometry, &lights, &tracer, &inner, &params};

  const std::size_t cells = static_cast<std::size_t>(params.m1) * static_cast<std::size_t>(params.m2);
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  const auto start = std::chrono::steady_clock::now();
  // Rays per point (each slot written by the one worker that bakes the point).
  std::vector<RayCounts> point_rays(stats != nullptr ? n : 0);

  const auto bake_point = [&](std::size_t i) {
    const SamplePoint& pt = samples.points[i];
    const SurfaceHit hit = geometry.point(samples.mesh, pt.primitive, pt.triangle, pt.barycentric);
    const RayCounts before = thread_ray_counts();
    Rng rng(derive_seed(params.seed, i));
    std::vector<Spectrum> rgb(cells);
    if (params.mode == BakeMode::per_direction)
      detail::bake_point_per_direction(ctx, hit, rng, rgb);
    else
      detail::bake_point_shared_incident(ctx, hit, rng, rgb);
    if (stats != nullptr) {
      const RayCounts after = thread_ray_counts();
      point_rays[i] = {after.intersect - before.intersect, after.occluded - before.occluded};
    }
    for (std::size_t c = 0; c < cells; ++c) {
      const glm::vec3 ycc = rgb_to_ycbcr(rgb[c]);
      for (int plane = 0; plane < 3; ++plane) slf.planes[static_cast<std::size_t>(plane)].values[i * cells + c] = ycc[plane];
    }
  };
  const auto report = [&] {
    const std::lock_guard lock(progress_mutex);
    if (!progress({"bake", samples.name, done.load(), n})) stop.store(true);
  };

  tbb::task_arena arena(params.threads > 0 ? params.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        if (stop.load()) return;
        bake_point(i);
        done.fetch_add(1);
        if (progress) report();
      }
    });
  });
  if (done.load() < n) throw Cancelled("bake", done.load(), n);
  if (stats != nullptr) {
    *stats = {};
    for (const RayCounts& r : point_rays) {
      stats->intersect_rays += r.intersect;
      stats->occluded_rays += r.occluded;
    }
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  slf.peak = light_peak_luminance(scene);
  if (!(slf.peak > 0.0f)) {
    const std::vector<float>& y = slf.plane(PlaneId::y).values;
    const float brightest = y.empty() ? 0.0f : *std::max_element(y.begin(), y.end());
    slf.peak = brightest > 0.0f ? brightest : 1.0f;
  }
  return slf;
}

} // namespace slf::cook
