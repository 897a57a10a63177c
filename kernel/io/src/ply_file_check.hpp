#pragma once
// Private to the kernel: the PLY part of check_mesh_file (mesh_file_check.hpp).
#include <cstdint>
#include <filesystem>
#include <istream>

#include "mesh_file_check.hpp"

namespace ccm::detail {

// `in` is the file at `path`, opened in binary, `size` bytes long. Throws MeshError naming
// the file when its header declares more than it can hold, a text body holds a non-finite
// number, or OpenMesh's PLY reader would loop for ever or run out of memory on it. A file
// whose first line is not "ply" passes with nothing declared.
DeclaredMesh check_ply(std::istream& in, const std::filesystem::path& path, std::uint64_t size);

}  // namespace ccm::detail
