#pragma once
// The edges of a triangle mesh as a weighted graph (compressed rows, both directions), with
// bind-pose edge lengths as weights: the graph on which geodesic distances are measured.
#include <ccm/core/mesh.hpp>
#include <cstdint>
#include <span>
#include <vector>

namespace ccm {

struct EdgeTo {
  std::uint32_t vertex = 0;
  double length = 0.0;
};

class MeshEdgeGraph {
 public:
  MeshEdgeGraph() = default;
  // Every triangle side becomes an undirected edge (shared sides once). Neighbours are sorted
  // by index, so everything built on the graph is deterministic.
  explicit MeshEdgeGraph(const Mesh& mesh);

  std::size_t vertex_count() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::span<const EdgeTo> neighbours(std::uint32_t v) const {
    return {edges_.data() + offsets_[v], edges_.data() + offsets_[v + 1]};
  }

 private:
  std::vector<std::uint32_t> offsets_;
  std::vector<EdgeTo> edges_;
};

}  // namespace ccm
