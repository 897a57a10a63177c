#pragma once
// Private to the kernel: a cheap pass over a mesh file (OBJ, OFF, PLY, STL) before a reader
// (OpenMesh, Assimp) sees it. Readers trust the counts a header declares and allocate for
// them, read "nan" as a parse failure and silently drop faces they cannot add (docs/rigs.md
// has the cases). This pass refuses such files with a message naming the file (and the line,
// for text formats) and tells the caller what the file declares, so that a reader that
// returns less can be caught. The PLY part is ply_file_check.cpp.
#include <cstdint>
#include <filesystem>
#include <optional>

namespace ccm::detail {

struct DeclaredMesh {
  std::optional<std::uint64_t> vertices;   // OFF/PLY header, OBJ 'v' lines
  std::optional<std::uint64_t> faces;      // OFF/PLY header, OBJ 'f' lines, STL facets
  std::optional<std::uint64_t> triangles;  // OBJ and STL: faces fanned into triangles
};

// Throws MeshError naming `path` when a header count is not a number or declares more elements
// than the file's size can hold, a text file holds a non-finite coordinate ("nan", "inf", or a
// number that overflows a double), or an OBJ face has fewer than 3 vertices or an index out of
// range. Files of other extensions, or that do not look like their extension, pass with
// nothing declared (the reader then reports them).
DeclaredMesh check_mesh_file(const std::filesystem::path& path);

}  // namespace ccm::detail
