// SPDX-License-Identifier: Apache-2.0
// Overlap detection in UV space (uv_overlap.h): triangles are bucketed by their bounding
// boxes in a uniform grid of about one triangle per cell, and each candidate pair is tested
// once, in the cell that holds the lower corner of the two boxes' intersection, by the area
// of the triangles' intersection (convex clipping, uv_geometry.h).
#include "uv_overlap.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

namespace slf::cook::place {

namespace {

struct Box {
  glm::dvec2 lo, hi;
};

Box bounds(const Tri2& t) {
  return {glm::min(t[0], glm::min(t[1], t[2])), glm::max(t[0], glm::max(t[1], t[2]))};
}

int cell_of(double x, int cells) {
  return std::clamp(static_cast<int>(std::floor(x * cells)), 0, cells - 1);
}

} // namespace

std::size_t count_uv_overlaps(const std::vector<UvTriangle>& triangles) {
  const std::size_t n = triangles.size();
  if (n < 2) return 0;
  const int cells =
      std::clamp(static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))), 1, 512);
  std::vector<Box> boxes(n);
  std::vector<double> areas(n);
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(cells) * cells);
  for (std::size_t i = 0; i < n; ++i) {
    const Tri2& t = triangles[i].uv;
    boxes[i] = bounds(t);
    areas[i] = degenerate(t) ? 0.0 : std::abs(signed_area2(t[0], t[1], t[2])) * 0.5;
    if (areas[i] == 0.0) continue; // a zero-area triangle overlaps nothing
    for (int y = cell_of(boxes[i].lo.y, cells); y <= cell_of(boxes[i].hi.y, cells); ++y) {
      for (int x = cell_of(boxes[i].lo.x, cells); x <= cell_of(boxes[i].hi.x, cells); ++x) {
        grid[static_cast<std::size_t>(y) * cells + x].push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  std::size_t overlaps = 0;
  for (int cy = 0; cy < cells; ++cy) {
    for (int cx = 0; cx < cells; ++cx) {
      const auto& cell = grid[static_cast<std::size_t>(cy) * cells + cx];
      for (std::size_t a = 0; a < cell.size(); ++a) {
        for (std::size_t b = a + 1; b < cell.size(); ++b) {
          const std::uint32_t i = cell[a];
          const std::uint32_t j = cell[b];
          const glm::dvec2 lo = glm::max(boxes[i].lo, boxes[j].lo);
          const glm::dvec2 hi = glm::min(boxes[i].hi, boxes[j].hi);
          // Boxes that only touch cannot hold an intersection of positive area.
          if (!(lo.x < hi.x && lo.y < hi.y)) continue;
          if (cell_of(lo.x, cells) != cx || cell_of(lo.y, cells) != cy) continue;
          const Tri2& tj = triangles[j].uv;
          const double area = intersection_area(triangles[i].uv, tj.data(), 3);
          const double tolerance = std::max(1e-5 * std::min(areas[i], areas[j]), 1e-14);
          if (area > tolerance && ++overlaps >= kMaxCountedOverlaps) return overlaps;
        }
      }
    }
  }
  return overlaps;
}

} // namespace slf::cook::place
