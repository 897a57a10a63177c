#pragma once
// Private to the kernel. Assimp 5.2 aborts the whole process (ai_assert) on some malformed
// FBX files, which no pre-check of ours recognises yet: such a file is read once in a forked
// child first, so that a crash there becomes an InputError naming the file, not a crash of
// the suite.
#include <filesystem>

namespace ccm::detail {

// Reads `file` with Assimp (the same post-processing `flags`) in a child process when it is
// an FBX file; throws InputError when the child dies or exits abnormally. Other formats, and
// systems where fork fails, are not probed.
void probe_fbx_import_in_child(const std::filesystem::path& file, unsigned flags);

}  // namespace ccm::detail
