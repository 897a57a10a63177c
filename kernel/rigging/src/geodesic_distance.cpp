#include <ccm/rigging/geodesic_distance.hpp>
#include <functional>
#include <queue>
#include <utility>

namespace ccm {

std::vector<std::uint32_t> GeodesicField::path_to_source(std::uint32_t v) const {
  std::vector<std::uint32_t> path;
  if (!reached(v)) return path;
  for (std::uint32_t u = v; u != kNone; u = predecessor[u]) path.push_back(u);
  return path;
}

GeodesicField geodesic_distance(const MeshEdgeGraph& graph,
                                const std::vector<std::uint32_t>& sources) {
  const std::size_t n = graph.vertex_count();
  GeodesicField field;
  field.distance.assign(n, std::numeric_limits<double>::infinity());
  field.nearest_source.assign(n, GeodesicField::kNone);
  field.predecessor.assign(n, GeodesicField::kNone);
  // (distance, vertex) in a min-heap: equal distances pop in index order.
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (const std::uint32_t s : sources) {
    if (s >= n || field.distance[s] == 0.0) continue;
    field.distance[s] = 0.0;
    field.nearest_source[s] = s;
    queue.emplace(0.0, s);
  }
  std::vector<bool> settled(n, false);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (settled[v]) continue;
    settled[v] = true;
    for (const EdgeTo& e : graph.neighbours(v)) {
      const double candidate = d + e.length;
      // On an exact tie keep the path through the lower-indexed predecessor: deterministic.
      if (candidate < field.distance[e.vertex] ||
          (candidate == field.distance[e.vertex] && !settled[e.vertex] &&
           field.nearest_source[e.vertex] != e.vertex && v < field.predecessor[e.vertex])) {
        field.distance[e.vertex] = candidate;
        field.nearest_source[e.vertex] = field.nearest_source[v];
        field.predecessor[e.vertex] = v;
        queue.emplace(candidate, e.vertex);
      }
    }
  }
  return field;
}

}  // namespace ccm
