#include <ccm/core/mesh_edges.hpp>
#include <ccm/rigging/mesh_edge_graph.hpp>

namespace ccm {

MeshEdgeGraph::MeshEdgeGraph(const Mesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  const std::vector<MeshEdge> edges = mesh_edges(mesh.triangles);
  // Each edge {a, b} is a neighbour of both ends (a degenerate one of its only end, once).
  offsets_.assign(n + 1, 0);
  for (const MeshEdge& e : edges) {
    ++offsets_[e.a + 1];
    if (e.b != e.a) ++offsets_[e.b + 1];
  }
  for (std::size_t v = 0; v < n; ++v) offsets_[v + 1] += offsets_[v];
  edges_.resize(offsets_[n]);
  // Filled in edge order, every row comes out sorted: v's neighbours below it arrive from the
  // edges (x, v), ordered by x, all before the edges (v, y), ordered by y.
  std::vector<std::uint32_t> next(offsets_.begin(), offsets_.end() - 1);
  auto add = [&](std::uint32_t from, std::uint32_t to) {
    edges_[next[from]++] = EdgeTo{to, (mesh.positions[from] - mesh.positions[to]).norm()};
  };
  for (const MeshEdge& e : edges) {
    add(e.a, e.b);
    if (e.b != e.a) add(e.b, e.a);
  }
}

}  // namespace ccm
