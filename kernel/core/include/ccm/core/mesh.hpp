#pragma once
// A triangle mesh as flat arrays. Deformers read and write these arrays directly; OpenMesh
// is used where topology or file formats are needed (mesh_io.hpp, mesh_topology.hpp).
#include <ccm/core/errors.hpp>
#include <ccm/core/geometry_types.hpp>
#include <cstddef>
#include <string>
#include <vector>

namespace ccm {

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
};

// Throws MeshError when a triangle index is out of range, a triangle repeats a vertex, or a
// position is not finite. `source` names the file or generator in the message.
void validate_mesh(const Mesh& mesh, const std::string& source);

}  // namespace ccm
