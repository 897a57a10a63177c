#pragma once
// The volume mesh of the elastic reference: CGAL Mesh_3 on the closed bind surface (a
// polyhedral domain). The only translation unit that compiles Mesh_3.
#include <array>
#include <ccm/core/geometry_types.hpp>
#include <ccm/core/mesh.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace ccm::validators::detail {

struct TetMesh {
  std::vector<Vec3> vertices;
  // Positively oriented: (v1 - v0) x (v2 - v0) . (v3 - v0) > 0.
  std::vector<std::array<std::uint32_t, 4>> tets;
};

// `surface` must be closed (caps included); `cell_size` bounds tet circumradii and surface
// facet sizes, `facet_distance` how far the tet boundary may stray from the surface. The
// result is deterministic (Mesh_3's random generators are seeded, no time-limited optimiser).
// Throws ReferenceError naming `name` when Mesh_3 produces no tet.
TetMesh tetrahedralise(const Mesh& surface, double cell_size, double facet_distance,
                       const std::string& name);

}  // namespace ccm::validators::detail
