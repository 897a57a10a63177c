#pragma once
// Reading and writing meshes through OpenMesh (OBJ, PLY, OFF, STL; chosen by extension).
#include <ccm/core/mesh.hpp>
#include <ccm/util/atomic_file.hpp>
#include <filesystem>

namespace ccm {

// Throws MeshError naming the file when it is missing, unreadable, empty or not triangles.
Mesh read_mesh(const std::filesystem::path& path);

// Writes atomically: a temporary file beside `path`, then a rename. Refuses to replace an
// existing file unless `overwrite` is Overwrite::kYes.
void write_mesh(const std::filesystem::path& path, const Mesh& mesh, Overwrite overwrite);

}  // namespace ccm
