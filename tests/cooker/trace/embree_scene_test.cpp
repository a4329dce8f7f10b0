// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/trace/embree_scene.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "bake_test_scenes.h"

namespace slf::cook {
namespace {

Scene quad_scene() {
  Scene s;
  s.materials.push_back(test::lambert_material(glm::vec3(0.5f)));
  // The unit square in z = 0 facing +z, TEXCOORD_0 = (x, y).
  test::add_mesh(s, test::make_quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0), "floor");
  return s;
}

TEST(BakeEmbree, IntersectReturnsInterpolatedHitData) {
  const Scene s = quad_scene();
  const EmbreeScene geo(s);
  Ray ray;
  ray.origin = {0.25f, 0.6f, 2.0f};
  ray.direction = {0, 0, -1};
  const auto hit = geo.intersect(ray);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 2.0f, 1e-5f);
  EXPECT_EQ(hit->mesh, 0);
  EXPECT_EQ(hit->primitive, 0);
  EXPECT_NEAR(hit->position.x, 0.25f, 1e-5f);
  EXPECT_NEAR(hit->position.y, 0.6f, 1e-5f);
  EXPECT_NEAR(hit->uv[0].x, 0.25f, 1e-5f);
  EXPECT_NEAR(hit->uv[0].y, 0.6f, 1e-5f);
  EXPECT_NEAR(hit->geometric_normal.z, 1.0f, 1e-6f);
  EXPECT_NEAR(hit->normal.z, 1.0f, 1e-6f);
  EXPECT_FALSE(hit->has_tangent);
  // The hit is the point() of its own triangle and barycentrics.
  const SurfaceHit p = geo.point(hit->mesh, hit->primitive, hit->triangle, hit->barycentric);
  EXPECT_NEAR(glm::length(p.position - hit->position), 0.0f, 1e-6f);

  EXPECT_TRUE(geo.occluded(ray));
  ray.tmax = 1.5f;
  EXPECT_FALSE(geo.occluded(ray));
  EXPECT_FALSE(geo.intersect(ray));
  ray.tmax = std::numeric_limits<float>::infinity();
  ray.origin = {1.5f, 0.5f, 2.0f}; // beside the square
  EXPECT_FALSE(geo.intersect(ray));
  EXPECT_FALSE(geo.occluded(ray));
}

// record_rays sees every query with its own range and type, and nothing once it is off.
TEST(BakeEmbree, RecordRaysSeesEveryQuery) {
  const Scene s = quad_scene();
  const EmbreeScene geo(s);
  std::vector<RecordedRay> rays;
  geo.record_rays(&rays);
  Ray ray;
  ray.origin = {0.25f, 0.6f, 2.0f};
  ray.direction = {0, 0, -1};
  EXPECT_TRUE(geo.intersect(ray));
  ray.tmax = 1.5f;
  EXPECT_FALSE(geo.occluded(ray));
  geo.record_rays(nullptr);
  EXPECT_TRUE(geo.occluded(Ray{ray.origin, ray.direction}));
  ASSERT_EQ(rays.size(), 2u);
  EXPECT_FALSE(rays[0].occluded);
  EXPECT_EQ(rays[0].origin, ray.origin);
  EXPECT_EQ(rays[0].direction, ray.direction);
  EXPECT_TRUE(std::isinf(rays[0].tmax));
  EXPECT_TRUE(rays[1].occluded);
  EXPECT_EQ(rays[1].tmax, 1.5f);
}

TEST(BakeEmbree, SpawnedRaysDoNotHitTheirOwnSurface) {
  const Scene s = quad_scene();
  const EmbreeScene geo(s);
  SurfaceHit h = geo.point(0, 0, 0, {0.3f, 0.2f});
  EXPECT_FALSE(geo.intersect(spawn_ray(h, glm::normalize(glm::vec3(0.3f, 0.1f, 1.0f)))));
  // Leaving through the back, the ray does not hit the surface it starts on either.
  const Ray down = spawn_ray(h, {0, 0, -1});
  EXPECT_FALSE(geo.occluded(down));
}

TEST(BakeEmbree, InwardBoxNormalsFaceTheCentre) {
  const Primitive box = test::make_inward_box({-1, -1, -1}, {1, 1, 1}, 0);
  for (std::size_t t = 0; t < box.triangle_count(); ++t) {
    const glm::vec3 p0 = box.positions[box.indices[3 * t]], p1 = box.positions[box.indices[3 * t + 1]],
                    p2 = box.positions[box.indices[3 * t + 2]];
    const glm::vec3 centroid = (p0 + p1 + p2) / 3.0f;
    EXPECT_LT(glm::dot(glm::cross(p1 - p0, p2 - p0), centroid), 0.0f) << "triangle " << t;
    EXPECT_LT(glm::dot(box.normals[box.indices[3 * t]], centroid), 0.0f) << "triangle " << t;
  }
}

TEST(BakeEmbree, RejectsNonFinitePositions) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Scene s = quad_scene();
    s.meshes[0].primitives[0].positions[2].y = bad;
    try {
      const EmbreeScene geo(s);
      FAIL() << "a non-finite position was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("floor primitive 0"), std::string::npos) << what;
      EXPECT_NE(what.find("vertex 2"), std::string::npos) << what;
      EXPECT_NE(what.find("non-finite"), std::string::npos) << what;
    }
  }
}

TEST(BakeEmbree, RejectsBadIndices) {
  Scene s = quad_scene();
  s.meshes[0].primitives[0].indices[4] = 9;
  EXPECT_THROW(EmbreeScene{s}, std::invalid_argument);
}

} // namespace
} // namespace slf::cook
