// SPDX-License-Identifier: Apache-2.0
// The bake's ray-tracing geometry: an Embree 3 scene built from an imported Scene, one
// triangle geometry per primitive, and ray queries that return interpolated hit data.
//
// Ownership: an EmbreeScene owns its RTCDevice and RTCScene (released by the destructor) and
// copies the triangle buffers into Embree; it keeps a reference to the Scene for
// interpolating vertex attributes, so the Scene must outlive it and must not change.
// Thread safety: the scene is committed in the constructor and read-only afterwards;
// intersect() and occluded() may be called from any number of threads at once.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "slf/cook/import/scene.h"
#include "slf/math/tangent_frame.h"

namespace slf::cook {

struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, 1.0f}; // need not be unit; t is in units of its length
  float tmin = 0.0f;
  float tmax = std::numeric_limits<float>::infinity();
};

// A point on a primitive's triangle with its interpolated vertex data.
struct SurfaceHit {
  float t = 0.0f;            // ray parameter (0 for hits made by point())
  int mesh = -1;             // Scene::meshes index
  int primitive = -1;        // index into that mesh's primitives
  std::uint32_t triangle = 0;
  glm::vec2 barycentric{0.0f}; // Embree's (u, v): p = (1 - u - v) p0 + u p1 + v p2
  glm::vec3 position{0.0f};
  glm::vec3 geometric_normal{0.0f, 0.0f, 1.0f}; // unit, normalize(cross(p1 - p0, p2 - p0))
  glm::vec3 normal{0.0f, 0.0f, 1.0f};           // unit interpolated shading normal
  glm::vec4 tangent{1.0f, 0.0f, 0.0f, 1.0f};    // interpolated glTF tangent when has_tangent
  bool has_tangent = false;
  std::array<glm::vec2, 2> uv{glm::vec2(0.0f), glm::vec2(0.0f)}; // TEXCOORD_0/1, 0 if absent
  glm::vec4 color{1.0f};     // COLOR_0, 1 if absent
  int material = 0;          // Scene::materials index

  // The tangent frame of the interpolated normal (and tangent when present), tangent_frame.h.
  TangentFrame frame() const;
};

// Offsets a ray origin at `hit` off the surface towards the side of `direction`, so that a
// ray leaving the surface does not hit it again: by 1e-4 times the largest of 1 and the
// position's largest absolute coordinate along the geometric normal (float hit points are
// accurate to a few ulps of the coordinates; this is far above that and below any feature
// size the sample scenes have).
inline glm::vec3 offset_origin(const SurfaceHit& hit, glm::vec3 direction);
// A ray from `hit` along `direction` (unit), with tmax = max_distance shortened by the same
// epsilon so that a shadow ray stops short of the surface it aims at.
inline Ray spawn_ray(const SurfaceHit& hit, glm::vec3 direction,
                     float max_distance = std::numeric_limits<float>::infinity());

namespace detail {
// The offset of offset_origin at position p: 1e-4 max(1, largest |coordinate|).
inline float offset_distance(glm::vec3 p) {
  const float m = std::max(std::max(std::abs(p.x), std::abs(p.y)), std::abs(p.z));
  return 1.0e-4f * std::max(1.0f, m);
}
} // namespace detail

// (Inline: the path tracer spawns two rays per vertex.)
inline glm::vec3 offset_origin(const SurfaceHit& hit, glm::vec3 direction) {
  const glm::vec3 ng = hit.geometric_normal;
  const float side = direction.x * ng.x + direction.y * ng.y + direction.z * ng.z;
  const glm::vec3 n = side >= 0.0f ? ng : -ng;
  return hit.position + n * detail::offset_distance(hit.position);
}

inline Ray spawn_ray(const SurfaceHit& hit, glm::vec3 direction, float max_distance) {
  Ray r;
  r.origin = offset_origin(hit, direction);
  r.direction = direction;
  r.tmin = 0.0f;
  r.tmax = std::isfinite(max_distance)
               ? max_distance - 2.0f * detail::offset_distance(hit.position + direction * max_distance)
               : max_distance;
  return r;
}

// Rays traced by EmbreeScene::intersect() and ::occluded() on the calling thread since it
// started, over all EmbreeScenes: a plain thread_local count (no synchronisation in the hot
// path). The SLF bake reads it before and after every point to report BakeStats.
struct RayCounts {
  std::uint64_t intersect = 0;
  std::uint64_t occluded = 0;
};
RayCounts thread_ray_counts();

// One query as EmbreeScene::intersect / ::occluded received it, for benchmarks that replay a
// bake's exact rays through bare rtcIntersect1 / rtcOccluded1 (the same scene and ray mix).
struct RecordedRay {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f};
  float tmin = 0.0f, tmax = 0.0f;
  bool occluded = false; // an occluded() query, else intersect()
};

class EmbreeScene {
public:
  // Builds and commits the scene. Throws std::invalid_argument naming the primitive if a
  // position is NaN or infinite or an index is out of range (the importer drops such
  // triangles; Embree would silently skip them), and std::runtime_error with the Embree
  // error code and what was being done if Embree reports an error.
  explicit EmbreeScene(const Scene& scene);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // The nearest hit in (ray.tmin, ray.tmax), or nullopt.
  std::optional<SurfaceHit> intersect(const Ray& ray) const;
  // The same into `hit` (left unchanged on a miss): true on a hit.
  bool intersect(const Ray& ray, SurfaceHit& hit) const;
  // Whether anything is hit in (ray.tmin, ray.tmax).
  bool occluded(const Ray& ray) const;

  // The hit data of the point with barycentrics (u, v) on a triangle, as intersect() returns
  // it (t = 0): light sampling on emissive triangles uses it. Preconditions: valid indices.
  SurfaceHit point(int mesh, int primitive, std::uint32_t triangle, glm::vec2 barycentric) const;

  // While `sink` is non-null every intersect() / occluded() call on any thread appends its
  // query to it (under a lock: for benchmarks only, it serialises the queries). Not to be
  // changed while queries run.
  void record_rays(std::vector<RecordedRay>* sink) const; // const: it changes no query result

  const Scene& scene() const { return *scene_; }
  // The committed RTCScene, as void* so that this header does not include Embree's: for
  // benchmarks that measure raw rtcIntersect1 / rtcOccluded1 throughput on the same BVH.
  void* native_scene() const;
  // Axis-aligned bounds of all triangles (lo > hi when the scene has none).
  glm::vec3 bounds_lo() const { return lo_; }
  glm::vec3 bounds_hi() const { return hi_; }

private:
  struct Impl;
  const Scene* scene_;
  std::unique_ptr<Impl> impl_;
  glm::vec3 lo_, hi_;
};

} // namespace slf::cook
