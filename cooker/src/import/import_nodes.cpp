// SPDX-License-Identifier: Apache-2.0
// The glTF node hierarchy (importer.h): world transforms (glTF 2.0, 3.5), and the mesh
// instances, cameras and punctual lights placed at each node.
#include "importer.h"

namespace slf::cook::import {

glm::dmat4 Importer::local_matrix(const tinygltf::Node& n) {
  const auto check = [](const std::vector<double>& v, std::size_t size, const char* what) {
    if (!v.empty() && v.size() != size) fail(fmt::format("{} has {} numbers, not {}", what, v.size(), size));
    for (double d : v)
      if (!std::isfinite(d)) fail(fmt::format("{} is not finite", what));
  };
  check(n.matrix, 16, "matrix");
  check(n.translation, 3, "translation");
  check(n.rotation, 4, "rotation");
  check(n.scale, 3, "scale");
  if (!n.matrix.empty()) return glm::make_mat4(n.matrix.data()); // column-major, as glTF stores it
  glm::dmat4 m(1.0);
  if (!n.translation.empty()) m[3] = glm::dvec4(n.translation[0], n.translation[1], n.translation[2], 1.0);
  if (!n.rotation.empty()) {
    glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]); // glTF stores x, y, z, w
    const double len = glm::length(q);
    if (!(len > 0.0)) fail("rotation is a zero quaternion");
    m = m * glm::dmat4(glm::mat3_cast(q / len));
  }
  if (!n.scale.empty()) m = m * glm::scale(glm::dmat4(1.0), glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

void Importer::traverse() {
  std::vector<int> roots;
  if (!model_.scenes.empty()) {
    std::size_t s = 0;
    if (model_.defaultScene >= 0) {
      if (static_cast<std::size_t>(model_.defaultScene) >= model_.scenes.size())
        fail(fmt::format("scene {} out of range ({} scenes)", model_.defaultScene, model_.scenes.size()));
      s = static_cast<std::size_t>(model_.defaultScene);
    }
    if (model_.scenes.size() > 1)
      scene_.warnings.push_back({ImportWarningCode::unused_feature,
                                 fmt::format("the file has {} scenes; only scene {} is imported", model_.scenes.size(), s)});
    roots = model_.scenes[s].nodes;
  } else {
    // No scenes: every node that is nobody's child is a root (the spec leaves such files to
    // the application; importing everything is the least surprising choice).
    std::vector<char> child(model_.nodes.size(), 0);
    for (const auto& n : model_.nodes)
      for (int c : n.children)
        if (c >= 0 && static_cast<std::size_t>(c) < child.size()) child[static_cast<std::size_t>(c)] = 1;
    for (std::size_t i = 0; i < model_.nodes.size(); ++i)
      if (!child[i]) roots.push_back(static_cast<int>(i));
  }

  std::vector<char> visited(model_.nodes.size(), 0);
  std::vector<std::pair<int, glm::dmat4>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, glm::dmat4(1.0));
  std::size_t instances = 0;
  while (!stack.empty()) {
    // Not a structured binding: clang 14 (the sanitizer build) cannot capture one in a lambda.
    const int index = stack.back().first;
    const glm::dmat4 parent = stack.back().second;
    stack.pop_back();
    if (index < 0 || static_cast<std::size_t>(index) >= model_.nodes.size())
      fail(fmt::format("node {} out of range ({} nodes)", index, model_.nodes.size()));
    const auto ui = static_cast<std::size_t>(index);
    if (visited[ui]) fail(fmt::format("node {} is reached twice: the node hierarchy must be a forest", index));
    visited[ui] = 1;
    if (++instances > options_.max_nodes) fail(fmt::format("more than max_nodes = {} nodes", options_.max_nodes));
    const tinygltf::Node& node = model_.nodes[ui];
    const std::string where = named("node", ui, node.name);
    const glm::dmat4 world = in_context(where, [&] { return parent * local_matrix(node); });
    place(ui, world, where);
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, world);
  }
}

// Instances node `ni`'s mesh, camera and light at `world`. Mesh errors name the mesh and
// primitive (each is decoded once, whichever node uses it); the rest names the node.
void Importer::place(std::size_t ni, const glm::dmat4& world, const std::string& where) {
  const tinygltf::Node& node = model_.nodes[ni];
  if (node.skin >= 0 && !warned_skin_) {
    warned_skin_ = true;
    scene_.warnings.push_back({ImportWarningCode::unused_feature, "skins are ignored (meshes are imported in their bind pose)"});
  }
  if (node.mesh >= 0) place_mesh(ni, world);
  in_context(where, [&] {
    if (node.camera >= 0) place_camera(ni, world);
    if (const auto ext = node.extensions.find("KHR_lights_punctual"); ext != node.extensions.end()) {
      const tinygltf::Value& light = ext->second.Get("light");
      if (!light.IsInt()) fail("KHR_lights_punctual: no integer 'light'");
      place_light(light.GetNumberAsInt(), world);
    }
  });
}

void Importer::place_mesh(std::size_t ni, const glm::dmat4& world) {
  const tinygltf::Node& node = model_.nodes[ni];
  if (static_cast<std::size_t>(node.mesh) >= model_.meshes.size())
    fail(fmt::format("{}: mesh {} out of range ({} meshes)", named("node", ni, node.name), node.mesh, model_.meshes.size()));
  const auto mi = static_cast<std::size_t>(node.mesh);
  const tinygltf::Mesh& gm = model_.meshes[mi];
  Mesh mesh;
  mesh.name = !node.name.empty() ? node.name : (!gm.name.empty() ? gm.name : fmt::format("node {}", ni));
  for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
    const std::optional<LocalPrimitive>& local = local_primitive(mi, pi);
    if (!local) continue;
    const tinygltf::Primitive& gp = gm.primitives[pi];
    Primitive prim;
    prim.name = fmt::format("{} ({})", primitive_name(mi, pi), named("node", ni, node.name));
    prim.gltf_mesh = static_cast<int>(mi);
    prim.gltf_primitive = static_cast<int>(pi);
    prim.gltf_node = static_cast<int>(ni);
    if (gp.material >= 0) {
      if (static_cast<std::size_t>(gp.material) >= model_.materials.size())
        fail(fmt::format("{}: material {} out of range ({} materials)", primitive_name(mi, pi), gp.material, model_.materials.size()));
      prim.material = gp.material;
    } else {
      prim.material = default_material();
    }
    import::BuildReport report;
    import::build_primitive(*local, world, options_.missing_normals, prim, report);
    note(prim, report);
    if (prim.indices.empty()) {
      scene_.warnings.push_back({ImportWarningCode::empty_primitive, fmt::format("{}: no triangles: skipped", prim.name)});
      ++scene_.stats.skipped_primitives;
      continue;
    }
    scene_.stats.triangles += prim.triangle_count();
    if (scene_.stats.triangles > options_.max_total_triangles)
      fail(fmt::format("the scene has more than max_total_triangles = {} triangles", options_.max_total_triangles));
    scene_.stats.vertices += prim.positions.size();
    ++scene_.stats.primitives;
    mesh.primitives.push_back(std::move(prim));
  }
  if (!mesh.primitives.empty()) scene_.meshes.push_back(std::move(mesh));
}

void Importer::note(const Primitive& prim, const import::BuildReport& r) {
  scene_.stats.nonfinite_vertices += r.nonfinite_vertices;
  scene_.stats.dropped_nonfinite_triangles += r.dropped_triangles;
  scene_.stats.generated_normals += r.generated_normals ? 1 : 0;
  scene_.stats.generated_tangents += r.generated_tangents ? 1 : 0;
  if (r.dropped_triangles != 0)
    scene_.warnings.push_back({ImportWarningCode::dropped_non_finite,
                               fmt::format("{}: {} vertices have NaN or Inf positions; {} triangles using them dropped", prim.name,
                                           r.nonfinite_vertices, r.dropped_triangles)});
  if (r.repaired != 0)
    scene_.warnings.push_back({ImportWarningCode::repaired_attributes,
                               fmt::format("{}: {} non-finite or zero normals, tangents, UVs or colours replaced", prim.name,
                                           r.repaired)});
  if (r.ignored_tangents)
    scene_.warnings.push_back({ImportWarningCode::ignored_tangents,
                               fmt::format("{}: TANGENT ignored because NORMAL is missing (glTF 2.0, 3.7.2.1); tangents regenerated",
                                           prim.name)});
}

void Importer::place_camera(std::size_t ni, const glm::dmat4& world) {
  const tinygltf::Node& node = model_.nodes[ni];
  if (static_cast<std::size_t>(node.camera) >= model_.cameras.size())
    fail(fmt::format("camera {} out of range ({} cameras)", node.camera, model_.cameras.size()));
  const tinygltf::Camera& c = model_.cameras[static_cast<std::size_t>(node.camera)];
  Camera out;
  out.name = !c.name.empty() ? c.name : named("node", ni, node.name);
  in_context(named("camera", static_cast<std::size_t>(node.camera), c.name), [&] {
    if (c.type == "perspective") {
      const auto& p = c.perspective;
      out.yfov = in_range(p.yfov, 1e-6, std::numbers::pi - 1e-6, "yfov");
      out.znear = in_range(p.znear, 1e-30, 1e30, "znear");
      out.zfar = p.zfar == 0.0 ? 0.0f : in_range(p.zfar, p.znear, 1e30, "zfar");
      out.aspect_ratio = p.aspectRatio == 0.0 ? 0.0f : in_range(p.aspectRatio, 1e-6, 1e6, "aspectRatio");
    } else if (c.type == "orthographic") {
      const auto& o = c.orthographic;
      out.orthographic = true;
      out.xmag = in_range(std::abs(o.xmag), 1e-30, 1e30, "xmag");
      out.ymag = in_range(std::abs(o.ymag), 1e-30, 1e30, "ymag");
      out.znear = in_range(o.znear, 0.0, 1e30, "znear");
      out.zfar = in_range(o.zfar, o.znear + 1e-30, 1e30, "zfar");
    } else {
      fail(fmt::format("type '{}' is not perspective or orthographic", c.type));
    }
    // The node's frame without scale or shear: back = +Z, up = +Y made orthogonal to it.
    const glm::dvec3 back = glm::normalize(glm::dvec3(world[2]));
    glm::dvec3 up = glm::dvec3(world[1]);
    up = glm::normalize(up - back * glm::dot(back, up));
    const glm::dvec3 right = glm::cross(up, back);
    const glm::mat4 frame(glm::vec4(glm::vec3(right), 0), glm::vec4(glm::vec3(up), 0), glm::vec4(glm::vec3(back), 0),
                          glm::vec4(glm::vec3(world[3]), 1));
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(frame[k].x) || !std::isfinite(frame[k].y) || !std::isfinite(frame[k].z))
        fail("the node transform gives no camera frame (zero scale?)");
    out.world_from_camera = frame;
  });
  scene_.cameras.push_back(out);
}

void Importer::place_light(int li, const glm::dmat4& world) {
  if (li < 0 || static_cast<std::size_t>(li) >= model_.lights.size())
    fail(fmt::format("KHR_lights_punctual: light {} out of range ({} lights)", li, model_.lights.size()));
  const tinygltf::Light& l = model_.lights[static_cast<std::size_t>(li)];
  PunctualLight out;
  out.name = l.name.empty() ? fmt::format("light {}", li) : l.name;
  in_context(named("light", static_cast<std::size_t>(li), l.name), [&] {
    if (l.type == "point") out.type = LightType::point;
    else if (l.type == "spot") out.type = LightType::spot;
    else if (l.type == "directional") out.type = LightType::directional;
    else fail(fmt::format("type '{}' is not point, spot or directional", l.type));
    out.color = vec3_of(l.color, glm::vec3(1.0f), 0.0, 1e30, "color");
    out.intensity = in_range(l.intensity, 0.0, 1e30, "intensity");
    out.range = in_range(l.range, 0.0, 1e30, "range");
    if (out.type == LightType::spot) {
      out.outer_cone_angle = in_range(l.spot.outerConeAngle, 0.0, std::numbers::pi / 2, "outerConeAngle");
      out.inner_cone_angle = in_range(l.spot.innerConeAngle, 0.0, out.outer_cone_angle, "innerConeAngle");
      if (!(out.inner_cone_angle < out.outer_cone_angle) && out.outer_cone_angle > 0.0f)
        fail("innerConeAngle must be less than outerConeAngle");
    }
    if (l.extras.IsObject() && l.extras.Has("radius")) {
      const double r = finite_number(l.extras.Get("radius"), "extras.radius");
      if (out.type != LightType::point) fail("extras.radius is only supported on point lights");
      out.radius = in_range(r, 0.0, 1e30, "extras.radius");
    }
    out.position = glm::vec3(world[3]);
    const glm::dvec3 d = glm::dmat3(world) * glm::dvec3(0, 0, -1);
    const double len = glm::length(d);
    if (!(len > 0.0) || !std::isfinite(len)) fail("the node transform gives no light direction (zero scale?)");
    out.direction = glm::vec3(d / len);
    if (!std::isfinite(out.position.x) || !std::isfinite(out.position.y) || !std::isfinite(out.position.z))
      fail("the light's position is not finite");
  });
  scene_.lights.push_back(out);
}

} // namespace slf::cook::import
