#pragma once
// Private to validators: the undirected edges of a triangle mesh with the faces on either
// side, built once per rig for the edge-strain and dihedral metrics.
#include <ccm/kernel/geometry_types.hpp>
#include <cstdint>
#include <span>
#include <vector>

namespace ccm::validators::detail {

struct MeshEdge {
  std::uint32_t a = 0, b = 0;  // a < b
  // The faces on either side; right_face == kNoFace on a boundary (or when more than two
  // faces share the edge: the mesh is then non-manifold and the caller knows it).
  std::uint32_t left_face = 0, right_face = 0;
  static constexpr std::uint32_t kNoFace = 0xffffffffu;
};

// Edges sorted by (a, b): deterministic order for deterministic sums.
std::vector<MeshEdge> collect_edges(std::span<const Triangle> triangles);

}  // namespace ccm::validators::detail
