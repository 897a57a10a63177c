#pragma once
// Private to the kernel: a pass over a glTF 2.0 file (.gltf, or the JSON chunk of a .glb)
// before Assimp reads it. Assimp 5.2 copies an accessor's elements out of its buffer view
// without adding the accessor's own byteOffset to the bound: an accessor one byte past the
// end of its view read out of bounds (found by fuzz/fuzz_rig_import.cpp).
#include <filesystem>

namespace ccm::detail {

// Throws InputError naming `path` and the accessor or buffer view when an accessor's
// elements (byteOffset + stride x (count - 1) + element size) overrun its buffer view, or a
// buffer view overruns its buffer. Files that are not glTF, or whose JSON does not parse,
// pass untouched (the importer reports them).
void check_gltf_file(const std::filesystem::path& path);

}  // namespace ccm::detail
