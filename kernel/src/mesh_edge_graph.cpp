#include <algorithm>
#include <ccm/kernel/mesh_edge_graph.hpp>
#include <utility>

namespace ccm {

MeshEdgeGraph::MeshEdgeGraph(const Mesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> directed;
  directed.reserve(mesh.triangle_count() * 6);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      directed.emplace_back(a, b);
      directed.emplace_back(b, a);
    }
  std::sort(directed.begin(), directed.end());
  directed.erase(std::unique(directed.begin(), directed.end()), directed.end());
  offsets_.assign(n + 1, 0);
  for (const auto& [a, b] : directed) ++offsets_[a + 1];
  for (std::size_t v = 0; v < n; ++v) offsets_[v + 1] += offsets_[v];
  edges_.resize(directed.size());
  for (std::size_t k = 0; k < directed.size(); ++k) {
    const auto [a, b] = directed[k];
    edges_[k] = EdgeTo{b, (mesh.positions[a] - mesh.positions[b]).norm()};
  }
}

}  // namespace ccm
