#pragma once
// Geodesic distance on a mesh approximated by shortest paths along its edges (Dijkstra over
// bind-pose edge lengths), from many sources at once.
#include <ccm/rigging/mesh_edge_graph.hpp>
#include <cstdint>
#include <limits>
#include <vector>

namespace ccm {

struct GeodesicField {
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  std::vector<double> distance;               // +infinity where no source is reachable
  std::vector<std::uint32_t> nearest_source;  // the source the distance was measured from
  std::vector<std::uint32_t> predecessor;     // next vertex towards that source (kNone at one)

  bool reached(std::uint32_t v) const { return nearest_source[v] != kNone; }
  // The vertices from `v` to its nearest source, both included (empty when unreachable).
  std::vector<std::uint32_t> path_to_source(std::uint32_t v) const;
};

// Multi-source Dijkstra. Ties are broken by vertex index, so the result does not depend on
// the order of `sources` or on the machine.
GeodesicField geodesic_distance(const MeshEdgeGraph& graph,
                                const std::vector<std::uint32_t>& sources);

}  // namespace ccm
