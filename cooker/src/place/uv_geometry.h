// SPDX-License-Identifier: Apache-2.0
// Exact-enough 2D geometry in UV space for sample placement: triangle areas, convex clipping,
// a box-triangle separating-axis test and the nearest point of a triangle. Double precision
// throughout, so that the tolerances in uv_overlap.cpp and texel_raster.cpp sit far above the
// rounding error of UVs that arrive as floats.
#pragma once

#include <array>
#include <cstdint>

#include <glm/vec2.hpp>

namespace slf::cook::place {

using Tri2 = std::array<glm::dvec2, 3>;

// One triangle of an object in the UV set being placed, with where it came from.
struct UvTriangle {
  int primitive = -1;
  std::uint32_t triangle = 0;
  Tri2 uv{};
};

// Twice the signed area (positive counter-clockwise).
double signed_area2(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c);

// True when the triangle is (numerically) a segment or a point: twice its area is below
// 1e-12 of its longest edge squared, or exactly zero.
bool degenerate(const Tri2& t);

// Area of the intersection of triangle `subject` with the convex polygon `clip` (n corners,
// either orientation, n <= 4). Zero when either is degenerate.
double intersection_area(const Tri2& subject, const glm::dvec2* clip, int n);

// Whether the axis-aligned box [lo, hi] shrunk by `shrink` on every side meets the closed
// triangle (separating axis theorem: the box axes and each non-zero edge's normal). Correct
// for degenerate triangles too: a segment or a point meets the boxes it touches.
bool box_meets_triangle(glm::dvec2 lo, glm::dvec2 hi, const Tri2& t, double shrink);

struct NearestPoint {
  glm::dvec2 barycentric{0.0}; // Embree's (u, v): weights of corners 1 and 2
  glm::dvec2 point{0.0};       // the point itself
  bool inside = false;         // p lies in the (non-degenerate) closed triangle
};

// The point of the closed triangle nearest to p, as clamped barycentrics. Degenerate
// triangles are handled as their edges; ties go to the earlier edge (0-1, 1-2, 2-0).
NearestPoint nearest_point(const Tri2& t, glm::dvec2 p);

} // namespace slf::cook::place
