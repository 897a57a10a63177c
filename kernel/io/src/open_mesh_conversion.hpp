#pragma once
// Private to the kernel: the OpenMesh type the suite uses and conversions to flat arrays.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <ccm/core/mesh.hpp>

namespace ccm::detail {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OpenTriMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// Returns the number of faces OpenMesh refused (complex edges or vertices).
std::size_t to_open_mesh(const Mesh& mesh, OpenTriMesh& out);
Mesh from_open_mesh(const OpenTriMesh& mesh);

}  // namespace ccm::detail
