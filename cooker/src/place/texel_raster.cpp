// SPDX-License-Identifier: Apache-2.0
// Conservative texel rasterization and dilation (texel_raster.h, placement.h).
//
// Coverage asks whether a texel's square and a triangle share more than a sliver 1e-7 texels
// wide, so that a triangle edge lying exactly on a texel boundary does not claim the texel
// beyond it; a triangle that covers no texel under that test (a zero-area triangle on a texel
// boundary) is rasterized again with the closed test, so every triangle covers a texel.
#include "texel_raster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace slf::cook::place {

namespace {

constexpr double kCoverageShrink = 1e-7; // texels

int texel_of(double x, int res) {
  return std::clamp(static_cast<int>(std::floor(x)), 0, res - 1);
}

} // namespace

TexelPlacement place_texels(const std::vector<UvTriangle>& triangles, int res, int rings) {
  const std::size_t texels = static_cast<std::size_t>(res) * static_cast<std::size_t>(res);
  // Per texel, the best covering triangle so far and its score: +inf when the triangle
  // contains the texel centre, else its overlap area with the texel; -1 when uncovered.
  // Ties keep the earlier triangle, so the choice follows (primitive, triangle) order.
  std::vector<std::int32_t> best(texels, -1);
  std::vector<float> score(texels, -1.0f);
  const double scale = static_cast<double>(res);

  for (std::size_t ti = 0; ti < triangles.size(); ++ti) {
    Tri2 t = triangles[ti].uv;
    for (auto& c : t) c *= scale; // texel units
    const bool flat = degenerate(t);
    const glm::dvec2 lo = glm::min(t[0], glm::min(t[1], t[2]));
    const glm::dvec2 hi = glm::max(t[0], glm::max(t[1], t[2]));
    const int x0 = texel_of(lo.x, res), x1 = texel_of(hi.x, res);
    const int y0 = texel_of(lo.y, res), y1 = texel_of(hi.y, res);
    // The window holds every texel the triangle's box touches from below, so the closed
    // pass always finds one.
    for (double shrink : {kCoverageShrink, 0.0}) {
      bool any = false;
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const glm::dvec2 tlo(x, y);
          const glm::dvec2 thi(x + 1, y + 1);
          if (!box_meets_triangle(tlo, thi, t, shrink)) continue;
          any = true;
          float s = 0.0f;
          if (!flat && nearest_point(t, (tlo + thi) * 0.5).inside) {
            s = std::numeric_limits<float>::infinity();
          } else if (!flat) {
            const glm::dvec2 quad[4] = {tlo, {thi.x, tlo.y}, thi, {tlo.x, thi.y}};
            s = static_cast<float>(intersection_area(t, quad, 4));
          }
          const std::size_t k = static_cast<std::size_t>(y) * res + x;
          if (s > score[k]) {
            score[k] = s;
            best[k] = static_cast<std::int32_t>(ti);
          }
        }
      }
      if (any) break;
    }
  }

  TexelPlacement out;
  out.lookup.assign(texels, -1);
  std::vector<glm::dvec2> sample_uv; // per point, in texel units, for dilation's "nearest"
  for (int y = 0; y < res; ++y) {
    for (int x = 0; x < res; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * res + x;
      if (best[k] < 0) continue;
      const UvTriangle& tri = triangles[static_cast<std::size_t>(best[k])];
      Tri2 t = tri.uv;
      for (auto& c : t) c *= scale;
      const NearestPoint np = nearest_point(t, glm::dvec2(x + 0.5, y + 0.5));
      out.lookup[k] = static_cast<std::int32_t>(out.points.size());
      out.points.push_back({tri.primitive, tri.triangle, glm::vec2(np.barycentric)});
      sample_uv.push_back(np.point);
    }
  }
  out.covered = out.points.size();

  // Each ring reads the grid as the previous ring left it, so ring r reaches exactly the
  // texels at Chebyshev distance r from the covered ones.
  std::vector<std::pair<std::size_t, std::int32_t>> fills;
  for (int ring = 0; ring < rings; ++ring) {
    fills.clear();
    for (int y = 0; y < res; ++y) {
      for (int x = 0; x < res; ++x) {
        const std::size_t k = static_cast<std::size_t>(y) * res + x;
        if (out.lookup[k] >= 0) continue;
        const glm::dvec2 centre(x + 0.5, y + 0.5);
        std::int32_t pick = -1;
        double pick_d2 = 0.0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= res || ny >= res) continue;
            const std::int32_t idx = out.lookup[static_cast<std::size_t>(ny) * res + nx];
            if (idx < 0) continue;
            const glm::dvec2 d = sample_uv[static_cast<std::size_t>(idx)] - centre;
            const double d2 = glm::dot(d, d);
            if (pick < 0 || d2 < pick_d2) {
              pick = idx;
              pick_d2 = d2;
            }
          }
        }
        if (pick >= 0) fills.emplace_back(k, pick);
      }
    }
    if (fills.empty()) break;
    for (const auto& [k, idx] : fills) out.lookup[k] = idx;
    out.dilated += fills.size();
  }
  return out;
}

} // namespace slf::cook::place
