#include <fmt/format.h>

#include <ccm/core/mesh.hpp>

namespace ccm {

void validate_mesh(const Mesh& mesh, const std::string& source) {
  if (mesh.positions.empty() || mesh.triangles.empty())
    throw MeshError(fmt::format("{}: empty mesh ({} vertices, {} triangles)", source,
                                mesh.positions.size(), mesh.triangles.size()));
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!mesh.positions[v].allFinite())
      throw MeshError(fmt::format("{}: vertex {} has a non-finite coordinate ({}, {}, {})", source,
                                  v, mesh.positions[v].x(), mesh.positions[v].y(),
                                  mesh.positions[v].z()));
  }
  const auto n = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    if (t[0] >= n || t[1] >= n || t[2] >= n)
      throw MeshError(fmt::format("{}: triangle {} refers to vertex {} but the mesh has {}", source,
                                  f, std::max({t[0], t[1], t[2]}), n));
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw MeshError(fmt::format("{}: triangle {} repeats a vertex ({}, {}, {})", source, f, t[0],
                                  t[1], t[2]));
  }
}

}  // namespace ccm
