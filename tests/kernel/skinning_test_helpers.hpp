#pragma once
// Measurements the CoR and DDM tests share: the enclosed volume and the largest distance of
// two outputs.
#include <ccm/core/mesh.hpp>
#include <span>
#include <vector>

namespace ccm::testing {

// The signed volume a closed, outward oriented surface encloses (divergence theorem).
inline double enclosed_volume(std::span<const Vec3> p, std::span<const Triangle> triangles) {
  double six_v = 0.0;
  for (const Triangle& t : triangles) six_v += p[t[0]].dot(p[t[1]].cross(p[t[2]]));
  return six_v / 6.0;
}

inline double max_distance(std::span<const Vec3> a, std::span<const Vec3> b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

}  // namespace ccm::testing
