// SPDX-License-Identifier: Apache-2.0
// Embree 3 scene construction and ray queries (Embree 3 API reference: rtcNewDevice,
// rtcSetDeviceErrorFunction, rtcSetNewGeometryBuffer, rtcIntersect1, rtcOccluded1).
#include "slf/cook/trace/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

namespace slf::cook {
namespace {

const char* error_name(RTCError code) {
  switch (code) {
  case RTC_ERROR_NONE: return "RTC_ERROR_NONE";
  case RTC_ERROR_UNKNOWN: return "RTC_ERROR_UNKNOWN";
  case RTC_ERROR_INVALID_ARGUMENT: return "RTC_ERROR_INVALID_ARGUMENT";
  case RTC_ERROR_INVALID_OPERATION: return "RTC_ERROR_INVALID_OPERATION";
  case RTC_ERROR_OUT_OF_MEMORY: return "RTC_ERROR_OUT_OF_MEMORY";
  case RTC_ERROR_UNSUPPORTED_CPU: return "RTC_ERROR_UNSUPPORTED_CPU";
  case RTC_ERROR_CANCELLED: return "RTC_ERROR_CANCELLED";
  }
  return "unknown RTCError";
}

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

thread_local RayCounts tls_ray_counts;

// normalize(cross(p1 - p0, p2 - p0)), +z for a degenerate triangle (SurfaceHit::geometric_normal).
glm::vec3 face_normal(const Primitive& prim, std::size_t i0, std::size_t i1, std::size_t i2) {
  const glm::vec3 ng = glm::cross(prim.positions[i1] - prim.positions[i0], prim.positions[i2] - prim.positions[i0]);
  const float len = glm::length(ng);
  return len > 0.0f ? ng / len : glm::vec3(0.0f, 0.0f, 1.0f);
}

// Every bake ray is incoherent (hemisphere samples from scattered points): tell Embree so once
// per query instead of its default, coherent-stream assumption.
void init_context(RTCIntersectContext& context) {
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
}

} // namespace

// Embree reports errors through a C callback, and an exception must not unwind through
// Embree's C frames; so the callback only records the message, and check() (called after
// every Embree call that can fail during the build) turns it into an exception with context.
struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<std::pair<int, int>> geometry; // geomID -> (mesh, primitive)
  // geomID -> the primitive and its triangles' unit geometric normals, so that a hit does not
  // walk Scene::meshes or recompute a cross product and a square root.
  struct Geometry {
    const Primitive* prim = nullptr;
    std::vector<glm::vec3> face_normals;
  };
  std::vector<Geometry> geometries;
  std::vector<RecordedRay>* recorder = nullptr;
  std::mutex record_mutex;
  std::mutex mutex;
  std::string last_error;

  static void on_error(void* user, RTCError code, const char* message) {
    auto* self = static_cast<Impl*>(user);
    const std::lock_guard lock(self->mutex);
    if (self->last_error.empty())
      self->last_error = std::string(error_name(code)) + ": " + (message != nullptr ? message : "");
  }

  void check(const std::string& context) {
    const RTCError code = device != nullptr ? rtcGetDeviceError(device) : rtcGetDeviceError(nullptr);
    std::string message;
    {
      const std::lock_guard lock(mutex);
      message = std::exchange(last_error, {});
    }
    if (code == RTC_ERROR_NONE && message.empty()) return;
    if (message.empty()) message = error_name(code);
    throw std::runtime_error("embree: " + context + ": " + message);
  }

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
};

RayCounts thread_ray_counts() { return tls_ray_counts; }

void* EmbreeScene::native_scene() const { return impl_->scene; }

TangentFrame SurfaceHit::frame() const {
  return has_tangent ? frame_from_normal_tangent(normal, tangent) : frame_from_normal(normal);
}

EmbreeScene::EmbreeScene(const Scene& scene) : scene_(&scene), impl_(std::make_unique<Impl>()) {
  // Validate everything before Embree sees it: Embree drops non-finite triangles silently.
  lo_ = glm::vec3(std::numeric_limits<float>::infinity());
  hi_ = -lo_;
  for (const Mesh& mesh : scene.meshes)
    for (const Primitive& prim : mesh.primitives) {
      if (prim.indices.size() % 3 != 0)
        throw std::invalid_argument(prim.name + ": index count " + std::to_string(prim.indices.size()) +
                                    " is not a multiple of 3");
      for (std::size_t i = 0; i < prim.positions.size(); ++i) {
        if (!finite(prim.positions[i]))
          throw std::invalid_argument(prim.name + ": vertex " + std::to_string(i) +
                                      " has a non-finite position; the bake requires finite geometry");
        lo_ = glm::min(lo_, prim.positions[i]);
        hi_ = glm::max(hi_, prim.positions[i]);
      }
      if (prim.normals.size() != prim.positions.size())
        throw std::invalid_argument(prim.name + ": " + std::to_string(prim.normals.size()) + " normals for " +
                                    std::to_string(prim.positions.size()) + " positions");
      for (std::size_t i = 0; i < prim.indices.size(); ++i)
        if (prim.indices[i] >= prim.positions.size())
          throw std::invalid_argument(prim.name + ": index " + std::to_string(i) + " = " +
                                      std::to_string(prim.indices[i]) + " is out of range");
      if (prim.material < 0 || static_cast<std::size_t>(prim.material) >= scene.materials.size())
        throw std::invalid_argument(prim.name + ": material " + std::to_string(prim.material) + " does not exist");
    }

  impl_->device = rtcNewDevice(nullptr);
  if (impl_->device == nullptr) impl_->check("creating the device");
  rtcSetDeviceErrorFunction(impl_->device, &Impl::on_error, impl_.get());
  impl_->scene = rtcNewScene(impl_->device);
  impl_->check("creating the scene");
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);

  for (std::size_t mi = 0; mi < scene.meshes.size(); ++mi) {
    const Mesh& mesh = scene.meshes[mi];
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const Primitive& prim = mesh.primitives[pi];
      if (prim.triangle_count() == 0) continue;
      RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
      impl_->check(prim.name + ": creating the geometry");
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), prim.positions.size()));
      auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), prim.triangle_count()));
      if (v == nullptr || idx == nullptr) {
        rtcReleaseGeometry(geom);
        impl_->check(prim.name + ": allocating buffers");
        throw std::runtime_error("embree: " + prim.name + ": allocating buffers failed");
      }
      for (std::size_t i = 0; i < prim.positions.size(); ++i)
        for (int c = 0; c < 3; ++c) v[3 * i + static_cast<std::size_t>(c)] = prim.positions[i][c];
      std::copy(prim.indices.begin(), prim.indices.end(), idx);
      rtcCommitGeometry(geom);
      const unsigned id = rtcAttachGeometry(impl_->scene, geom);
      rtcReleaseGeometry(geom);
      impl_->check(prim.name + ": attaching the geometry");
      if (id != impl_->geometry.size())
        throw std::runtime_error("embree: " + prim.name + ": unexpected geometry id " + std::to_string(id));
      impl_->geometry.emplace_back(static_cast<int>(mi), static_cast<int>(pi));
      Impl::Geometry g;
      g.prim = &prim;
      g.face_normals.resize(prim.triangle_count());
      for (std::size_t t = 0; t < g.face_normals.size(); ++t)
        g.face_normals[t] = face_normal(prim, prim.indices[3 * t], prim.indices[3 * t + 1], prim.indices[3 * t + 2]);
      impl_->geometries.push_back(std::move(g));
    }
  }
  rtcCommitScene(impl_->scene);
  impl_->check("committing the scene");
}

EmbreeScene::~EmbreeScene() = default;

namespace {

// The hit data of barycentrics b on `triangle` of `prim`, given its unit geometric normal.
SurfaceHit interpolate(const Primitive& prim, int mesh, int primitive, std::uint32_t triangle, glm::vec2 b,
                       glm::vec3 geometric_normal) {
  const std::size_t i0 = prim.indices[3 * triangle], i1 = prim.indices[3 * triangle + 1],
                    i2 = prim.indices[3 * triangle + 2];
  const float w0 = 1.0f - b.x - b.y, w1 = b.x, w2 = b.y;
  const auto lerp3 = [&](const auto& a) { return a[i0] * w0 + a[i1] * w1 + a[i2] * w2; };

  SurfaceHit h;
  h.mesh = mesh;
  h.primitive = primitive;
  h.triangle = triangle;
  h.barycentric = b;
  h.material = prim.material;
  h.position = lerp3(prim.positions);
  h.geometric_normal = geometric_normal;
  const glm::vec3 n = lerp3(prim.normals);
  const float nlen = glm::length(n);
  h.normal = nlen > 0.0f ? n / nlen : h.geometric_normal;
  if (!prim.tangents.empty()) {
    const glm::vec4 t = lerp3(prim.tangents);
    h.tangent = glm::vec4(glm::vec3(t), prim.tangents[i0].w < 0.0f ? -1.0f : 1.0f);
    h.has_tangent = glm::dot(glm::vec3(t), glm::vec3(t)) > 0.0f;
  }
  if (!prim.texcoord0.empty()) h.uv[0] = lerp3(prim.texcoord0);
  if (!prim.texcoord1.empty()) h.uv[1] = lerp3(prim.texcoord1);
  if (!prim.colors.empty()) h.color = lerp3(prim.colors);
  return h;
}

} // namespace

SurfaceHit EmbreeScene::point(int mesh, int primitive, std::uint32_t triangle, glm::vec2 b) const {
  const Primitive& prim = scene_->meshes[static_cast<std::size_t>(mesh)].primitives[static_cast<std::size_t>(primitive)];
  return interpolate(prim, mesh, primitive, triangle, b,
                     face_normal(prim, prim.indices[3 * triangle], prim.indices[3 * triangle + 1],
                                 prim.indices[3 * triangle + 2]));
}

void EmbreeScene::record_rays(std::vector<RecordedRay>* sink) const { impl_->recorder = sink; }

std::optional<SurfaceHit> EmbreeScene::intersect(const Ray& ray) const {
  SurfaceHit h;
  if (!intersect(ray, h)) return std::nullopt;
  return h;
}

bool EmbreeScene::intersect(const Ray& ray, SurfaceHit& out) const {
  if (impl_->recorder != nullptr) {
    const std::lock_guard lock(impl_->record_mutex);
    impl_->recorder->push_back({ray.origin, ray.direction, ray.tmin, ray.tmax, false});
  }
  RTCIntersectContext context;
  init_context(context);
  RTCRayHit rh{};
  rh.ray.org_x = ray.origin.x;
  rh.ray.org_y = ray.origin.y;
  rh.ray.org_z = ray.origin.z;
  rh.ray.dir_x = ray.direction.x;
  rh.ray.dir_y = ray.direction.y;
  rh.ray.dir_z = ray.direction.z;
  rh.ray.tnear = ray.tmin;
  rh.ray.tfar = ray.tmax;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  ++tls_ray_counts.intersect;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  const auto [mesh, primitive] = impl_->geometry[rh.hit.geomID];
  const Impl::Geometry& g = impl_->geometries[rh.hit.geomID];
  out = interpolate(*g.prim, mesh, primitive, rh.hit.primID, {rh.hit.u, rh.hit.v}, g.face_normals[rh.hit.primID]);
  out.t = rh.ray.tfar;
  return true;
}

bool EmbreeScene::occluded(const Ray& ray) const {
  if (impl_->recorder != nullptr) {
    const std::lock_guard lock(impl_->record_mutex);
    impl_->recorder->push_back({ray.origin, ray.direction, ray.tmin, ray.tmax, true});
  }
  RTCIntersectContext context;
  init_context(context);
  RTCRay r{};
  r.org_x = ray.origin.x;
  r.org_y = ray.origin.y;
  r.org_z = ray.origin.z;
  r.dir_x = ray.direction.x;
  r.dir_y = ray.direction.y;
  r.dir_z = ray.direction.z;
  r.tnear = ray.tmin;
  r.tfar = ray.tmax;
  r.mask = 0xFFFFFFFFu;
  rtcOccluded1(impl_->scene, &context, &r);
  ++tls_ray_counts.occluded;
  // Embree sets tfar to -inf when it finds a hit.
  return r.tfar < 0.0f && std::isinf(r.tfar);
}

} // namespace slf::cook
