#pragma once
// Area-weighted vertex normals of a triangle mesh (unit length; zero for a vertex with no
// triangle of non-zero area).
#include <ccm/core/mesh.hpp>
#include <vector>

namespace ccm {

std::vector<Vec3> vertex_normals(const Mesh& mesh);

}  // namespace ccm
