#pragma once
// Private to validators: a certificate that two faces meet nowhere, or only in the edge or
// vertex they share, so CGAL's pair test (PMP::internal::do_faces_intersect) would answer
// "no"; false when it cannot tell, and the exact test decides. It replaces nothing but work:
// on a fine mesh nearly every candidate pair is a pair of neighbours, most of them coplanar
// or nearly (a cylinder's quads, its flat direction), where CGAL's filtered predicates fall
// back to exact arithmetic. Every sign it relies on is certain for the double coordinates.
//   No shared vertex: the faces are apart along the axis joining their centres, or one face
//   lies strictly on one side of the other's plane.
//   Shared edge uv, apexes w and x: CGAL reports the pair only when the four points are
//   coplanar and w and x lie on the same side of uv. (v-u)x(w-u) . (v-u)x(x-u) < 0 puts them
//   on opposite sides in any plane through uv, coplanar or not.
//   Shared vertex v, others a, b and c, d: a plane through v with a, b strictly on one side
//   and c, d strictly on the other leaves v the only common point; so does a, b strictly on
//   one side of g's own plane (or c, d of f's).
// The arithmetic is a parameter (struct with Number, positive, negative, approximate, lower,
// upper): CGAL's intervals under upward rounding (surface_geometry.cpp), and ErrorBounded
// below, plain doubles carrying a bound on their rounding error, for a first pass that needs
// no change of rounding mode. Either can only say "certain" where the signs are.
#include <array>
#include <ccm/core/geometry_types.hpp>
#include <cmath>
#include <cstdint>

namespace ccm::validators::detail {

// A double and a bound on its distance from the exact value of the same expression.
struct ErrorBounded {
  double value;
  double error;
};

// Per operation: the rounding of the result (2^-52 is twice the unit roundoff) and an
// absolute term for underflow. The bounds themselves are rounded; positive() leaves room.
constexpr double kRoundingPerOperation = 0x1p-52;
constexpr double kUnderflowPerOperation = 1e-300;

inline ErrorBounded round_off(double value, double error) {
  return {value, error + kRoundingPerOperation * std::abs(value) + kUnderflowPerOperation};
}
inline ErrorBounded operator+(ErrorBounded a, ErrorBounded b) {
  return round_off(a.value + b.value, a.error + b.error);
}
inline ErrorBounded operator-(ErrorBounded a, ErrorBounded b) {
  return round_off(a.value - b.value, a.error + b.error);
}
inline ErrorBounded operator-(ErrorBounded a) {
  return {-a.value, a.error};
}
inline ErrorBounded operator*(ErrorBounded a, ErrorBounded b) {
  return round_off(a.value * b.value,
                   std::abs(a.value) * b.error + std::abs(b.value) * a.error + a.error * b.error);
}
inline ErrorBounded& operator+=(ErrorBounded& a, ErrorBounded b) {
  return a = a + b;
}

struct ErrorBoundedArithmetic {
  using Number = ErrorBounded;
  static Number exact(double x) { return {x, 0.0}; }
  static bool positive(const Number& x) { return x.value > (1.0 + 1e-6) * x.error; }
  static bool negative(const Number& x) { return -x.value > (1.0 + 1e-6) * x.error; }
  static double approximate(const Number& x) { return x.value; }
  // The bound of either covers the smaller (larger) of the two exact values.
  static Number lower(const Number& x, const Number& y) {
    return {std::min(x.value, y.value), std::max(x.error, y.error)};
  }
  static Number upper(const Number& x, const Number& y) {
    return {std::max(x.value, y.value), std::max(x.error, y.error)};
  }
};

template <class A>
class TouchCertificate {
 public:
  using N = typename A::Number;
  using P = std::array<N, 3>;

  // point(v): vertex v's coordinates as three A::Number.
  template <class PointOf>
  static bool touch_only(const std::array<std::uint32_t, 3>& f,
                         const std::array<std::uint32_t, 3>& g, const PointOf& point) {
    int shared = 0;
    std::array<bool, 3> f_shared{}, g_shared{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (f[i] == g[j]) {
          f_shared[i] = g_shared[j] = true;
          ++shared;
        }
    if (shared == 3) return false;
    if (shared == 0) return apart(point, f, g) || one_side(point, f, g) || one_side(point, g, f);
    std::array<P, 3> fs, fo, go;  // f's shared vertices, f's own, g's own
    int nfs = 0, nfo = 0, ngo = 0;
    for (int i = 0; i < 3; ++i) {
      if (f_shared[i])
        fs[nfs++] = point(f[i]);
      else
        fo[nfo++] = point(f[i]);
      if (!g_shared[i]) go[ngo++] = point(g[i]);
    }
    if (shared == 2) {
      const P e = minus(fs[1], fs[0]);
      return A::negative(dot(cross(e, minus(fo[0], fs[0])), cross(e, minus(go[0], fs[0]))));
    }
    const P a = minus(fo[0], fs[0]), b = minus(fo[1], fs[0]);
    const P c = minus(go[0], fs[0]), d = minus(go[1], fs[0]);
    // The normal needs no certainty, only the four signs do: it is rounded freely, from the
    // unit directions of the four edges (so a long edge does not tilt it), which separate the
    // faces of a fan whenever one face at least lies between them.
    const Vec3 n = direction(a) + direction(b) - direction(c) - direction(d);
    const P normal{A::exact(n.x()), A::exact(n.y()), A::exact(n.z())};
    if (A::positive(dot(a, normal)) && A::positive(dot(b, normal)) && A::negative(dot(c, normal)) &&
        A::negative(dot(d, normal)))
      return true;
    const P ng = cross(c, d), nf = cross(a, b);
    return same_strict_sign(dot(ng, a), dot(ng, b)) || same_strict_sign(dot(nf, c), dot(nf, d));
  }

 private:
  static P minus(const P& a, const P& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
  static N dot(const P& a, const P& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  static P cross(const P& a, const P& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }
  static bool same_strict_sign(const N& x, const N& y) {
    return (A::positive(x) && A::positive(y)) || (A::negative(x) && A::negative(y));
  }
  static Vec3 direction(const P& x) {
    const Vec3 m(A::approximate(x[0]), A::approximate(x[1]), A::approximate(x[2]));
    const double length = m.norm();
    return length > 0.0 ? Vec3(m / length) : Vec3::Zero();
  }

  // Every corner of g strictly on one side of f's plane: the faces are disjoint.
  template <class PointOf>
  static bool one_side(const PointOf& point, const std::array<std::uint32_t, 3>& f,
                       const std::array<std::uint32_t, 3>& g) {
    const P p0 = point(f[0]);
    const P normal = cross(minus(point(f[1]), p0), minus(point(f[2]), p0));
    const N s0 = dot(normal, minus(point(g[0]), p0));
    return same_strict_sign(s0, dot(normal, minus(point(g[1]), p0))) &&
           same_strict_sign(s0, dot(normal, minus(point(g[2]), p0)));
  }

  // Every vertex of f beyond a value that every vertex of g stays below, along the axis
  // joining the centroids (rounded freely: only the comparisons are certified). It separates
  // the faces of a fine mesh that only their boxes bring together (neighbours of neighbours
  // on a curved or flat strip, where both planes pass through the other face).
  template <class PointOf>
  static bool apart(const PointOf& point, const std::array<std::uint32_t, 3>& f,
                    const std::array<std::uint32_t, 3>& g) {
    std::array<P, 3> pf, pg;
    Vec3 cf = Vec3::Zero(), cg = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      pf[i] = point(f[i]);
      pg[i] = point(g[i]);
      for (int k = 0; k < 3; ++k) {
        cf[k] += A::approximate(pf[i][k]);
        cg[k] += A::approximate(pg[i][k]);
      }
    }
    const Vec3 v = cf - cg;
    const P axis{A::exact(v.x()), A::exact(v.y()), A::exact(v.z())};
    N f_low = dot(pf[0], axis), g_high = dot(pg[0], axis);
    for (int i = 1; i < 3; ++i) {
      f_low = A::lower(f_low, dot(pf[i], axis));
      g_high = A::upper(g_high, dot(pg[i], axis));
    }
    return A::positive(f_low - g_high);
  }
};

}  // namespace ccm::validators::detail
