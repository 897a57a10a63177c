#include <fmt/format.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <ccm/kernel/atomic_file.hpp>
#include <ccm/kernel/mesh_io.hpp>

#include "open_mesh_conversion.hpp"

namespace ccm {
namespace fs = std::filesystem;

Mesh read_mesh(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw MeshError(fmt::format("{}: no such file", path.string()));
  if (!fs::is_regular_file(path, ec))
    throw MeshError(fmt::format("{}: not a regular file", path.string()));
  detail::OpenTriMesh om;
  OpenMesh::IO::Options options;
  if (!OpenMesh::IO::read_mesh(om, path.string(), options))
    throw MeshError(
        fmt::format("{}: OpenMesh cannot read it (unknown format or malformed)", path.string()));
  Mesh mesh = detail::from_open_mesh(om);
  validate_mesh(mesh, path.string());
  return mesh;
}

void write_mesh(const fs::path& path, const Mesh& mesh, bool overwrite) {
  validate_mesh(mesh, path.string());
  write_atomically(path, overwrite ? Overwrite::kYes : Overwrite::kNo, [&](const fs::path& tmp) {
    detail::OpenTriMesh om;
    if (const auto refused = detail::to_open_mesh(mesh, om); refused != 0)
      throw MeshError(fmt::format("{}: {} faces are non-manifold and cannot be written",
                                  path.string(), refused));
    OpenMesh::IO::Options options;
    if (!OpenMesh::IO::write_mesh(om, tmp.string(), options, 17))
      throw MeshError(fmt::format("{}: OpenMesh cannot write this format", path.string()));
  });
}

}  // namespace ccm
