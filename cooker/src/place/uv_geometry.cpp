// SPDX-License-Identifier: Apache-2.0
// 2D geometry for sample placement (uv_geometry.h). Clipping is Sutherland & Hodgman (1974);
// the box-triangle test is the separating axis theorem as in Akenine-Moller's triangle-box
// overlap test, reduced to 2D.
#include "uv_geometry.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace slf::cook::place {

double signed_area2(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool degenerate(const Tri2& t) {
  const double a2 = std::abs(signed_area2(t[0], t[1], t[2]));
  double longest = 0.0;
  for (int i = 0; i < 3; ++i) {
    const glm::dvec2 e = t[(i + 1) % 3] - t[i];
    longest = std::max(longest, glm::dot(e, e));
  }
  return a2 == 0.0 || a2 <= 1e-12 * longest;
}

namespace {

// Polygon buffer for clipping: a triangle clipped by a quad has at most 3 + 4 corners.
struct Poly {
  std::array<glm::dvec2, 8> v{};
  int n = 0;
};

double polygon_area(const Poly& p) {
  double a2 = 0.0;
  for (int i = 0; i < p.n; ++i) {
    const glm::dvec2 a = p.v[i];
    const glm::dvec2 b = p.v[(i + 1) % p.n];
    a2 += a.x * b.y - a.y * b.x;
  }
  return std::abs(a2) * 0.5;
}

// Keeps the part of `in` on the left of (or on) the directed line a -> b.
Poly clip_half_plane(const Poly& in, glm::dvec2 a, glm::dvec2 b) {
  Poly out;
  for (int i = 0; i < in.n; ++i) {
    const glm::dvec2 p = in.v[i];
    const glm::dvec2 q = in.v[(i + 1) % in.n];
    const double sp = signed_area2(a, b, p);
    const double sq = signed_area2(a, b, q);
    if (sp >= 0.0 && out.n < 8) out.v[out.n++] = p;
    if ((sp >= 0.0) != (sq >= 0.0) && out.n < 8) {
      const double t = sp / (sp - sq);
      out.v[out.n++] = p + (q - p) * t;
    }
  }
  return out;
}

} // namespace

double intersection_area(const Tri2& subject, const glm::dvec2* clip, int n) {
  if (n < 3 || degenerate(subject)) return 0.0;
  double clip_a2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const glm::dvec2 a = clip[i];
    const glm::dvec2 b = clip[(i + 1) % n];
    clip_a2 += a.x * b.y - a.y * b.x;
  }
  if (clip_a2 == 0.0) return 0.0;
  Poly p;
  p.n = 3;
  for (int i = 0; i < 3; ++i) p.v[i] = subject[i];
  // Clip against each edge with the clip polygon taken counter-clockwise.
  for (int i = 0; i < n && p.n > 0; ++i) {
    const int j = (i + 1) % n;
    if (clip_a2 > 0.0) {
      p = clip_half_plane(p, clip[i], clip[j]);
    } else {
      p = clip_half_plane(p, clip[j], clip[i]);
    }
  }
  return p.n < 3 ? 0.0 : polygon_area(p);
}

bool box_meets_triangle(glm::dvec2 lo, glm::dvec2 hi, const Tri2& t, double shrink) {
  lo += glm::dvec2(shrink);
  hi -= glm::dvec2(shrink);
  const glm::dvec2 tlo = glm::min(t[0], glm::min(t[1], t[2]));
  const glm::dvec2 thi = glm::max(t[0], glm::max(t[1], t[2]));
  if (thi.x < lo.x || tlo.x > hi.x || thi.y < lo.y || tlo.y > hi.y) return false;
  const glm::dvec2 centre = (lo + hi) * 0.5;
  const glm::dvec2 half = (hi - lo) * 0.5;
  for (int i = 0; i < 3; ++i) {
    const glm::dvec2 e = t[(i + 1) % 3] - t[i];
    if (e.x == 0.0 && e.y == 0.0) continue;
    const glm::dvec2 axis(-e.y, e.x);
    double pmin = glm::dot(axis, t[0]);
    double pmax = pmin;
    for (int k = 1; k < 3; ++k) {
      const double d = glm::dot(axis, t[k]);
      pmin = std::min(pmin, d);
      pmax = std::max(pmax, d);
    }
    const double c = glm::dot(axis, centre);
    const double r = std::abs(axis.x) * half.x + std::abs(axis.y) * half.y;
    if (pmax < c - r || pmin > c + r) return false;
  }
  return true;
}

NearestPoint nearest_point(const Tri2& t, glm::dvec2 p) {
  NearestPoint out;
  if (!degenerate(t)) {
    const double a2 = signed_area2(t[0], t[1], t[2]);
    const double w0 = signed_area2(p, t[1], t[2]) / a2;
    const double w1 = signed_area2(t[0], p, t[2]) / a2;
    const double w2 = signed_area2(t[0], t[1], p) / a2;
    if (w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0) {
      out.barycentric = {w1, w2};
      out.point = p;
      out.inside = true;
      return out;
    }
  }
  double best = -1.0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const glm::dvec2 e = t[j] - t[i];
    const double len2 = glm::dot(e, e);
    const double s = len2 > 0.0 ? std::clamp(glm::dot(p - t[i], e) / len2, 0.0, 1.0) : 0.0;
    const glm::dvec2 q = t[i] + e * s;
    const double d2 = glm::dot(q - p, q - p);
    if (best < 0.0 || d2 < best) {
      best = d2;
      std::array<double, 3> w{0.0, 0.0, 0.0};
      w[static_cast<std::size_t>(i)] = 1.0 - s;
      w[static_cast<std::size_t>(j)] = s;
      out.barycentric = {w[1], w[2]};
      out.point = q;
    }
  }
  return out;
}

} // namespace slf::cook::place
