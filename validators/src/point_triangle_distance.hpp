#pragma once
// Private to validators: the distance from a point to a triangle, in plain double arithmetic
// (the closest-point regions of Ericson, "Real-Time Collision Detection", 5.1.5). The
// shared-faces Hausdorff distance evaluates it millions of times per frame, outside CGAL.
#include <algorithm>
#include <ccm/core/geometry_types.hpp>
#include <cmath>

namespace ccm::validators::detail {

// Squared distance from p to the segment ab (a point when a == b).
inline double squared_distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double length_sq = ab.squaredNorm();
  const double t = length_sq > 0.0 ? std::clamp((p - a).dot(ab) / length_sq, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).squaredNorm();
}

// Squared distance from p to the triangle abc. A degenerate (collinear) triangle is the
// union of its edges, so the face region's division never sees a zero area.
inline double squared_distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                           const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.squaredNorm();  // vertex a
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.squaredNorm();  // vertex b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {  // edge ab
    const double v = d1 / (d1 - d3);
    return (p - (a + v * ab)).squaredNorm();
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.squaredNorm();  // vertex c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {  // edge ac
    const double w = d2 / (d2 - d6);
    return (p - (a + w * ac)).squaredNorm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {  // edge bc
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (p - (b + w * (c - b))).squaredNorm();
  }
  const double area = va + vb + vc;
  if (!(area > 0.0))
    return std::min({squared_distance_to_segment(p, a, b), squared_distance_to_segment(p, b, c),
                     squared_distance_to_segment(p, c, a)});
  const double v = vb / area, w = vc / area;  // inside the face
  return (p - (a + v * ab + w * ac)).squaredNorm();
}

inline double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::sqrt(squared_distance_to_triangle(p, a, b, c));
}

}  // namespace ccm::validators::detail
