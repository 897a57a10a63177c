#pragma once
// Small generated meshes for the renderer tests.
#include <ccm/core/mesh.hpp>
#include <cmath>

namespace ccm::render::testing {

// UV sphere of radius 1 at the origin, poles on y. With segments divisible by 4 and an even
// ring count, the vertices reach +-1 on every axis, so the bounding box is exactly [-1, 1]^3.
inline Mesh unit_sphere(int rings = 48, int segments = 96) {
  Mesh mesh;
  mesh.positions.emplace_back(0, 1, 0);
  for (int i = 1; i < rings; ++i) {
    const double theta = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * M_PI * j / segments;
      mesh.positions.emplace_back(std::sin(theta) * std::cos(phi), std::cos(theta),
                                  std::sin(theta) * std::sin(phi));
    }
  }
  mesh.positions.emplace_back(0, -1, 0);
  const auto ring_vertex = [&](int i, int j) {
    return static_cast<std::uint32_t>(1 + (i - 1) * segments + (j % segments));
  };
  const auto south = static_cast<std::uint32_t>(mesh.positions.size() - 1);
  for (int j = 0; j < segments; ++j) {
    mesh.triangles.push_back({0, ring_vertex(1, j + 1), ring_vertex(1, j)});
    mesh.triangles.push_back({south, ring_vertex(rings - 1, j), ring_vertex(rings - 1, j + 1)});
  }
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      mesh.triangles.push_back({ring_vertex(i, j), ring_vertex(i, j + 1), ring_vertex(i + 1, j)});
      mesh.triangles.push_back(
          {ring_vertex(i + 1, j), ring_vertex(i, j + 1), ring_vertex(i + 1, j + 1)});
    }
  return mesh;
}

inline Eigen::AlignedBox3d bounds_of(const Mesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const Vec3& p : mesh.positions) box.extend(p);
  return box;
}

}  // namespace ccm::render::testing
