// SPDX-License-Identifier: Apache-2.0
// slf-bake-speedup-bench: a measurement, not a test (build/bench/slf-bake-speedup-bench):
// bake time of the shared-incident estimator against the per-direction path tracer at about
// equal RMSE against a high-sample reference, on small glossy scenes (a GGX floor, alpha 0.2 and
// 0.05, with a spherical light: open, with a Lambert wall and a dim sky, and closed inside a
// Lambert room, alpha 0.2 and 0.6). Prints a table.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

#include "cooker/trace/bake_test_scenes.h"
#include "slf/cook/bake/slf_bake.h"

namespace slf::cook {
namespace {

struct Rig {
  explicit Rig(Scene s) : scene(std::move(s)), geometry(scene), lights(geometry) {}
  Scene scene;
  EmbreeScene geometry;
  Lights lights;
};

// open: floor + one wall under a dim sky (mostly direct light); closed: the floor inside a
// Lambert room (mostly multi-bounce light, long paths).
Scene glossy_scene(float alpha, bool closed) {
  Scene s;
  Material glossy;
  glossy.name = "glossy";
  glossy.base_color_factor = glm::vec4(0.9f, 0.8f, 0.6f, 1.0f);
  glossy.metallic_factor = 1.0f;
  glossy.roughness_factor = std::sqrt(alpha);
  s.materials.push_back(glossy);
  s.materials.push_back(test::lambert_material(glm::vec3(0.6f, 0.3f, 0.3f)));
  test::add_mesh(s, test::make_quad({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, 0), "floor");
  if (closed) {
    test::add_mesh(s, test::make_inward_box({-1.01f, -1.01f, -0.01f}, {1.01f, 1.01f, 2.0f}, 1), "room");
  } else {
    test::add_mesh(s, test::make_quad({-1, 1, 0}, {2, 0, 0}, {0, 0, 2}, 1), "wall"); // y = 1, facing -y
  }
  PunctualLight l;
  l.name = "sphere";
  l.position = {0.4f, -0.3f, 1.2f};
  l.intensity = 3.0f;
  l.radius = 0.15f;
  s.lights.push_back(l);
  if (!closed) {
    s.environment.kind = Environment::Kind::constant;
    s.environment.color = glm::vec3(0.1f, 0.12f, 0.15f);
  }
  return s;
}

ObjectSamples floor_grid(int side) {
  ObjectSamples o;
  o.name = "floor";
  o.mesh = 0;
  o.kind = PlacementKind::vertex;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      // Triangle 0 of the quad is (0,0), (1,0), (1,1) in (s, t): u + v = s, v = t, t <= s.
      const float sv = (static_cast<float>(i) + 0.5f) / static_cast<float>(side);
      const float tv = sv * (static_cast<float>(j) + 0.5f) / static_cast<float>(side);
      o.points.push_back({0, 0, glm::vec2(sv - tv, tv)});
    }
  return o;
}

double mean(const RawSlf& a) {
  double sum = 0.0;
  for (float v : a.plane(PlaneId::y).values) sum += v;
  return sum / static_cast<double>(a.plane(PlaneId::y).values.size());
}

double rmse(const RawSlf& a, const RawSlf& ref) {
  const auto& x = a.plane(PlaneId::y).values;
  const auto& y = ref.plane(PlaneId::y).values;
  double sum = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) sum += (x[i] - y[i]) * (x[i] - y[i]);
  return std::sqrt(sum / static_cast<double>(x.size()));
}

std::pair<RawSlf, double> timed_bake(const Rig& rig, const ObjectSamples& pts, const BakeParams& p) {
  const auto t0 = std::chrono::steady_clock::now();
  RawSlf slf = bake_slf(rig.geometry, rig.lights, pts, p);
  return {std::move(slf), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

void measure() {
  const std::vector<std::pair<float, bool>> cases{{0.2f, false}, {0.05f, false}, {0.2f, true}, {0.6f, true}};
  for (const auto& [alpha, closed] : cases) {
    const Rig rig(glossy_scene(alpha, closed));
    const ObjectSamples pts = floor_grid(2);
    BakeParams base;
    base.m1 = 32;
    base.m2 = 16;
    base.cell_strata = 4;
    base.threads = 2;
    BakeParams ref = base;
    ref.mode = BakeMode::per_direction;
    ref.direction_paths = closed ? 128 : 512;
    ref.cell_strata = 8;
    ref.seed = 99;
    const auto [reference, t_ref] = timed_bake(rig, pts, ref);
    std::printf("%s, alpha %.2f: reference (per_direction, 64 x %d paths per cell) %.1f s, mean(Y) %.5f\n",
                closed ? "closed room" : "open", alpha, ref.direction_paths, t_ref, mean(reference));
    for (int paths : {1, 4, 16, 64}) {
      BakeParams p = base;
      p.mode = BakeMode::per_direction;
      p.direction_paths = paths;
      const auto [slf, t] = timed_bake(rig, pts, p);
      std::printf("  per_direction  paths %4d            : %7.3f s  RMSE(Y) %.5f  mean(Y) %.5f\n", paths, t, rmse(slf, reference), mean(slf));
    }
    for (int n : {16, 64, 256}) {
      for (int guided : {1, 4}) {
        BakeParams p = base;
        p.incident_samples = n;
        p.guided_samples = guided;
        const auto [slf, t] = timed_bake(rig, pts, p);
        std::printf("  shared_incident N %4d guided %d : %7.3f s  RMSE(Y) %.5f  mean(Y) %.5f\n", n, guided, t, rmse(slf, reference), mean(slf));
      }
    }
  }
}

} // namespace
} // namespace slf::cook

int main() {
  slf::cook::measure();
  return 0;
}
