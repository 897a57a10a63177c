#pragma once
// Private to the kernel: a cheap pass over a Collada (.dae) file before Assimp reads it.
// Assimp 5.2's Collada reader reserves what an array's count="..." declares before reading
// the values, and mis-sizes its buffers when an index list holds something that is not a
// number (found by fuzz/fuzz_rig_import.cpp; docs/rigs.md).
#include <filesystem>

namespace ccm::detail {

// Throws InputError naming `path` when a <float_array>, <int_array>, <Name_array>, ... declares
// more values than it holds, or a <p>, <v>, <vcount> or <h> index list holds a token that is not
// an unsigned integer. Other extensions pass untouched.
void check_collada_file(const std::filesystem::path& path);

}  // namespace ccm::detail
