#include <algorithm>
#include <ccm/core/mesh_edges.hpp>
#include <tuple>
#include <utility>

namespace ccm {

std::vector<MeshEdge> mesh_edges(std::span<const Triangle> triangles) {
  // Every triangle side once, with its endpoints in ascending order; sorted, the sides of
  // one edge are adjacent and ordered by face.
  struct Side {
    std::uint32_t a, b, face;
    bool runs_a_to_b;
  };
  std::vector<Side> sides;
  sides.reserve(3 * triangles.size());
  for (std::uint32_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t from = triangles[f][k], to = triangles[f][(k + 1) % 3];
      sides.push_back({std::min(from, to), std::max(from, to), f, from <= to});
    }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });
  std::vector<MeshEdge> edges;
  edges.reserve(sides.size() / 2 + 1);
  for (std::size_t i = 0; i < sides.size();) {
    MeshEdge edge;
    edge.a = sides[i].a;
    edge.b = sides[i].b;
    edge.first_face = sides[i].face;
    std::size_t j = i;
    for (; j < sides.size() && sides[j].a == edge.a && sides[j].b == edge.b; ++j) {
      if (sides[j].runs_a_to_b) ++edge.sides_a_to_b;
      if (!sides[j].runs_a_to_b || edge.a == edge.b) ++edge.sides_b_to_a;
    }
    edge.sides = static_cast<std::uint32_t>(j - i);
    if (edge.sides == 2) edge.second_face = sides[i + 1].face;
    edges.push_back(edge);
    i = j;
  }
  return edges;
}

}  // namespace ccm
