#pragma once
// A rig library in a scenario (`kind = "rig_library"`): many rig files named at once, by a
// folder (with an optional glob) or by a list file, each becoming its own scene.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ccm::reports {

// The rig files of a folder whose names match `pattern` (a glob of *, ? and [...]; empty:
// the skinned formats Assimp reads, *.glb, *.gltf, *.fbx, *.dae, *.x, *.md5mesh, *.smd), in
// name order so that every machine lists them alike. Throws InputError naming the folder
// when it cannot be read or nothing matches.
std::vector<std::filesystem::path> list_rig_folder(const std::filesystem::path& folder,
                                                   const std::string& pattern);

// The paths of a list file: one per line, relative to the file's folder; blank lines and
// lines starting with '#' are skipped. Throws InputError naming the file when it cannot be
// read or lists nothing.
std::vector<std::filesystem::path> read_rig_list(const std::filesystem::path& file);

// Each rig's scene name: the file's stem, or its whole file name where two stems clash.
std::vector<std::string> rig_scene_names(const std::vector<std::filesystem::path>& rigs,
                                         std::string_view prefix);

}  // namespace ccm::reports
