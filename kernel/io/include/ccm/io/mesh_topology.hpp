#pragma once
// Topological facts about a mesh, computed with OpenMesh's half-edge structure.
#include <ccm/core/mesh.hpp>
#include <cstddef>

namespace ccm {

struct TopologyReport {
  bool manifold = true;  // every edge has at most two faces, every vertex one fan
  bool closed = true;    // no boundary edges
  bool consistently_oriented = true;
  std::size_t boundary_edges = 0;
  std::size_t non_manifold_elements = 0;  // faces OpenMesh refused plus non-manifold vertices
  std::size_t components = 0;
};

TopologyReport analyse_topology(const Mesh& mesh);

// Signed volume by the divergence theorem (sum of signed tetrahedra to the origin). Positive
// for a closed, outward-oriented mesh. Kernel-side check; the validators use CGAL.
double signed_volume(const Mesh& mesh);

}  // namespace ccm
