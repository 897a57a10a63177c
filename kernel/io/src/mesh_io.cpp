#include <fmt/format.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <ccm/io/mesh_io.hpp>
#include <ccm/util/atomic_file.hpp>
#include <iostream>
#include <sstream>

#include "mesh_file_check.hpp"
#include "open_mesh_conversion.hpp"

namespace ccm {
namespace fs = std::filesystem;

namespace {

// OpenMesh reports what it could not read on its error stream (routed to std::cerr) and goes
// on without the element. The text is caught here, to become part of our error message.
class CaptureOpenMeshErrors {
 public:
  CaptureOpenMeshErrors() : old_(std::cerr.rdbuf(sink_.rdbuf())) {}
  ~CaptureOpenMeshErrors() { std::cerr.rdbuf(old_); }
  CaptureOpenMeshErrors(const CaptureOpenMeshErrors&) = delete;
  CaptureOpenMeshErrors& operator=(const CaptureOpenMeshErrors&) = delete;
  std::string text() {
    omerr().flush();
    return sink_.str();
  }

 private:
  std::ostringstream sink_;
  std::streambuf* old_;
};

// What the OpenMesh complaint means, in the words of the mesh's problem; empty for warnings
// that do not lose anything (a missing material file, say).
std::string problem_in(const std::string& complaints) {
  const auto has = [&](const char* text) { return complaints.find(text) != std::string::npos; };
  if (has("complex edge"))
    return "a non-manifold edge (an edge shared by more than two faces, or by two faces of "
           "opposite orientation)";
  if (has("complex vertex")) return "a non-manifold vertex";
  if (has("invalid vertex index")) return "a face refers to a vertex index out of range";
  if (has("equal vertices")) return "a degenerate face (it repeats a vertex)";
  if (has("invalid faces"))
    return "faces that cannot be added (index out of range, repeated "
           "vertex or non-manifold edge)";
  if (has("end of file")) return "the file ends early: truncated";
  return {};
}

std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

// A triangle whose area is zero to rounding relative to the mesh's size: its normal, angles
// and cotangent weights are undefined, so it is refused rather than measured.
void reject_zero_area_triangles(const Mesh& mesh, const std::string& source) {
  Eigen::AlignedBox3d box;
  for (const Vec3& p : mesh.positions) box.extend(p);
  const double size2 = box.diagonal().squaredNorm();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3& a = mesh.positions[t[0]];
    const double twice_area = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm();
    if (!(twice_area > 1e-14 * size2))
      throw MeshError(
          fmt::format("{}: triangle {} (vertices {}, {}, {}) has zero area: a degenerate face",
                      source, f, t[0], t[1], t[2]));
  }
}

}  // namespace

Mesh read_mesh(const fs::path& path) {
  const std::string source = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw MeshError(fmt::format("{}: no such file", source));
  if (!fs::is_regular_file(path, ec))
    throw MeshError(fmt::format("{}: not a regular file", source));
  // Before OpenMesh allocates for what the header claims.
  const detail::DeclaredMesh declared = detail::check_mesh_file(path);
  detail::OpenTriMesh om;
  OpenMesh::IO::Options options;
  bool read = false;
  std::string complaints;
  {
    CaptureOpenMeshErrors capture;
    read = OpenMesh::IO::read_mesh(om, source, options);
    complaints = capture.text();
  }
  const std::string said =
      complaints.empty() ? "" : fmt::format(" (OpenMesh: \"{}\")", first_line(complaints));
  if (!read)
    throw MeshError(
        fmt::format("{}: OpenMesh cannot read it (unknown format or malformed){}", source, said));
  if (const std::string problem = problem_in(complaints); !problem.empty())
    throw MeshError(fmt::format("{}: {}{}", source, problem, said));
  // What OpenMesh returns must be what the file declares: it splits vertices to read around a
  // non-manifold vertex and drops faces it cannot add, in both cases without failing.
  if (declared.vertices && om.n_vertices() > *declared.vertices)
    throw MeshError(fmt::format(
        "{}: non-manifold: OpenMesh had to split vertices to read it ({} vertices declared, {} "
        "read){}",
        source, *declared.vertices, om.n_vertices(), said));
  if (declared.vertices && om.n_vertices() < *declared.vertices)
    throw MeshError(fmt::format(
        "{}: only {} of the {} declared vertices could be read: truncated or malformed{}", source,
        om.n_vertices(), *declared.vertices, said));
  const auto expected_faces = declared.triangles ? declared.triangles : declared.faces;
  if (expected_faces && om.n_faces() < *expected_faces)
    throw MeshError(fmt::format(
        "{}: only {} of the {} declared triangles could be read: truncated or malformed{}", source,
        om.n_faces(), *expected_faces, said));
  Mesh mesh = detail::from_open_mesh(om);
  validate_mesh(mesh, source);
  reject_zero_area_triangles(mesh, source);
  return mesh;
}

void write_mesh(const fs::path& path, const Mesh& mesh, Overwrite overwrite) {
  validate_mesh(mesh, path.string());
  write_atomically(path, overwrite, [&](const fs::path& tmp) {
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
