#include "open_mesh_conversion.hpp"

#include <iostream>
#include <sstream>

namespace ccm::detail {

std::size_t to_open_mesh(const Mesh& mesh, OpenTriMesh& out) {
  out.clear();
  std::vector<OpenTriMesh::VertexHandle> handles;
  handles.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions) handles.push_back(out.add_vertex({p.x(), p.y(), p.z()}));
  std::size_t refused = 0;
  // OpenMesh prints "complex edge" to its error stream for every refused face; silence it
  // here, the count is what we report.
  std::ostringstream sink;
  auto* old = std::cerr.rdbuf(sink.rdbuf());
  for (const Triangle& t : mesh.triangles) {
    if (!out.add_face(handles[t[0]], handles[t[1]], handles[t[2]]).is_valid()) ++refused;
  }
  std::cerr.rdbuf(old);
  return refused;
}

Mesh from_open_mesh(const OpenTriMesh& mesh) {
  Mesh out;
  out.positions.reserve(mesh.n_vertices());
  for (const auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    out.positions.emplace_back(p[0], p[1], p[2]);
  }
  out.triangles.reserve(mesh.n_faces());
  for (const auto fh : mesh.faces()) {
    Triangle t{};
    int k = 0;
    for (const auto vh : mesh.fv_range(fh)) {
      if (k < 3) t[k] = static_cast<std::uint32_t>(vh.idx());
      ++k;
    }
    if (k == 3) out.triangles.push_back(t);
  }
  return out;
}

}  // namespace ccm::detail
