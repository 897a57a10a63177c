#include "mesh_edges.hpp"

#include <algorithm>
#include <tuple>
#include <utility>

namespace ccm::validators::detail {

std::vector<MeshEdge> collect_edges(std::span<const Triangle> triangles) {
  struct HalfEdge {
    std::uint32_t a, b, face;
  };
  std::vector<HalfEdge> half;
  half.reserve(3 * triangles.size());
  for (std::uint32_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = triangles[f][k], b = triangles[f][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      half.push_back({a, b, f});
    }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });
  std::vector<MeshEdge> edges;
  edges.reserve(half.size() / 2 + 1);
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && half[j].a == half[i].a && half[j].b == half[i].b) ++j;
    MeshEdge e;
    e.a = half[i].a;
    e.b = half[i].b;
    e.left_face = half[i].face;
    e.right_face = (j - i == 2) ? half[i + 1].face : MeshEdge::kNoFace;
    edges.push_back(e);
    i = j;
  }
  return edges;
}

}  // namespace ccm::validators::detail
