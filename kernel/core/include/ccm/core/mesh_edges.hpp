#pragma once
// The undirected edges of a triangle mesh, each with the faces on it and how its triangle
// sides run: the one edge list that the topology census, the edge graph, the validators'
// edge metrics and the scene checks are all built from.
#include <ccm/core/geometry_types.hpp>
#include <cstdint>
#include <span>
#include <vector>

namespace ccm {

struct MeshEdge {
  static constexpr std::uint32_t kNoFace = 0xffffffffu;

  std::uint32_t a = 0, b = 0;           // a < b (a == b only for a triangle that repeats a vertex)
  std::uint32_t first_face = 0;         // the lowest-index face with a side on the edge
  std::uint32_t second_face = kNoFace;  // the other face, when exactly two sides lie on it
  std::uint32_t sides = 0;              // triangle sides on the edge
  // Of those, the sides running from a to b and from b to a. A side from a vertex to itself
  // runs both ways, so it counts in both.
  std::uint32_t sides_a_to_b = 0, sides_b_to_a = 0;

  bool boundary() const { return sides == 1; }
  bool interior() const { return second_face != kNoFace; }
  bool non_manifold() const { return sides > 2; }
};

// Edges sorted by (a, b): a deterministic order, so sums over them are deterministic.
// Indices are not checked (validate_mesh does that).
std::vector<MeshEdge> mesh_edges(std::span<const Triangle> triangles);

}  // namespace ccm
