#include <ccm/core/mesh_edges.hpp>
#include <ccm/io/mesh_topology.hpp>
#include <numeric>

#include "open_mesh_conversion.hpp"

namespace ccm {

TopologyReport analyse_topology(const Mesh& mesh) {
  TopologyReport report;
  // Edge census first: it sees what OpenMesh would refuse. An edge with two sides running
  // the same way means inconsistent orientation; with more than two sides, it is
  // non-manifold; with one, it is on the boundary.
  for (const MeshEdge& edge : mesh_edges(mesh.triangles)) {
    if (edge.sides_a_to_b > 1 || edge.sides_b_to_a > 1) report.consistently_oriented = false;
    if (edge.sides_a_to_b + edge.sides_b_to_a > 2) report.manifold = false;
    if (edge.boundary() && edge.a != edge.b) ++report.boundary_edges;
  }
  detail::OpenTriMesh om;
  const std::size_t refused = detail::to_open_mesh(mesh, om);
  std::size_t bad_vertices = 0;
  for (const auto vh : om.vertices())
    if (!om.is_manifold(vh)) ++bad_vertices;
  report.non_manifold_elements = refused + bad_vertices;
  if (report.non_manifold_elements > 0) report.manifold = false;
  report.closed = report.boundary_edges == 0 && report.manifold;

  // Components by union-find over triangle vertices (isolated vertices are ignored).
  std::vector<std::uint32_t> parent(mesh.positions.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<bool> used(mesh.positions.size(), false);
  for (const Triangle& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) used[t[k]] = true;
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  for (std::uint32_t v = 0; v < parent.size(); ++v)
    if (used[v] && find(v) == v) ++report.components;
  return report;
}

double signed_volume(const Mesh& mesh) {
  double six_v = 0.0;
  for (const Triangle& t : mesh.triangles) {
    const Vec3& a = mesh.positions[t[0]];
    const Vec3& b = mesh.positions[t[1]];
    const Vec3& c = mesh.positions[t[2]];
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

}  // namespace ccm
