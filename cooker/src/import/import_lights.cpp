// SPDX-License-Identifier: Apache-2.0
// Area lights (emissive primitives) and the environment (importer.h): the options'
// colour or .hdr, else the default sky when the scene has no light at all.
#include "importer.h"

namespace slf::cook::import {

void Importer::finish_lights() {
  for (std::size_t mi = 0; mi < scene_.meshes.size(); ++mi) {
    auto& prims = scene_.meshes[mi].primitives;
    for (std::size_t pi = 0; pi < prims.size(); ++pi) {
      Primitive& p = prims[pi];
      const Material& m = scene_.materials[static_cast<std::size_t>(p.material)];
      if (!m.emissive()) continue;
      p.area_light = true;
      double area = 0.0;
      for (std::size_t t = 0; t < p.indices.size(); t += 3) {
        const glm::dvec3 a(p.positions[p.indices[t]]), b(p.positions[p.indices[t + 1]]), c(p.positions[p.indices[t + 2]]);
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
      }
      scene_.area_lights.push_back({static_cast<int>(mi), static_cast<int>(pi), m.emission(), static_cast<float>(area)});
    }
  }

  Environment& env = scene_.environment;
  if (options_.environment) {
    const auto& o = *options_.environment;
    if (o.color && !o.hdr_path.empty()) fail("environment: give a colour or an .hdr path, not both");
    if (o.color) {
      env.kind = Environment::Kind::constant;
      env.color = glm::vec3(in_range(o.color->x, 0.0, 1e30, "environment colour"),
                            in_range(o.color->y, 0.0, 1e30, "environment colour"),
                            in_range(o.color->z, 0.0, 1e30, "environment colour"));
    } else if (!o.hdr_path.empty()) {
      in_context(fmt::format("environment '{}'", o.hdr_path.string()), [&] {
        const std::vector<unsigned char> bytes = budget_.read(o.hdr_path);
        const import::ImageLimits limits{options_.max_image_width, options_.max_image_height, options_.max_image_pixels};
        import::decode_hdr(bytes, limits, env.width, env.height, env.rgb);
        env.kind = Environment::Kind::lat_long;
        env.hdr_path = o.hdr_path;
        env.color = glm::vec3(in_range(o.hdr_scale.x, 0.0, 1e30, "hdr scale"), in_range(o.hdr_scale.y, 0.0, 1e30, "hdr scale"),
                              in_range(o.hdr_scale.z, 0.0, 1e30, "hdr scale"));
      });
    } else {
      fail("environment: neither a colour nor an .hdr path");
    }
  } else if (!scene_.has_light()) {
    env.kind = Environment::Kind::constant;
    env.color = glm::vec3(kDefaultSkyRadiance);
    env.is_default_sky = true;
    scene_.warnings.push_back({ImportWarningCode::default_sky,
                               "the scene has no light (no KHR_lights_punctual light, no emissive material, no environment): "
                               "lit by the default uniform white sky (radiance 1)"});
  }
}

} // namespace slf::cook::import
