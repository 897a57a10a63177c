#include <fmt/format.h>
#include <fnmatch.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/reports/rig_library.hpp>
#include <fstream>
#include <map>

namespace ccm::reports {

namespace fs = std::filesystem;

namespace {

bool is_rig_format(const fs::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  // A glTF's .bin and textures sit beside it: only the files a rig is opened by.
  for (const char* known : {".glb", ".gltf", ".fbx", ".dae", ".x", ".md5mesh", ".smd"})
    if (extension == known) return true;
  return false;
}

}  // namespace

std::vector<fs::path> list_rig_folder(const fs::path& folder, const std::string& pattern) {
  std::error_code ec;
  std::vector<fs::path> rigs;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const std::string name = entry.path().filename().string();
    const bool wanted = pattern.empty() ? is_rig_format(entry.path())
                                        : ::fnmatch(pattern.c_str(), name.c_str(), 0) == 0;
    if (wanted) rigs.push_back(entry.path());
  }
  if (ec)
    throw InputError(
        fmt::format("{}: cannot list the rig library folder: {}", folder.string(), ec.message()));
  if (rigs.empty())
    throw InputError(fmt::format("{}: no rig file in the folder{}", folder.string(),
                                 pattern.empty() ? std::string(" (*.glb, *.gltf, *.fbx, ...)")
                                                 : fmt::format(" matches '{}'", pattern)));
  std::sort(rigs.begin(), rigs.end());
  return rigs;
}

std::vector<fs::path> read_rig_list(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot read the rig list", file.string()));
  std::vector<fs::path> rigs;
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    line = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    fs::path path(line);
    rigs.push_back(path.is_relative() ? file.parent_path() / path : path);
  }
  if (rigs.empty()) throw InputError(fmt::format("{}: the rig list names no file", file.string()));
  return rigs;
}

std::vector<std::string> rig_scene_names(const std::vector<fs::path>& rigs,
                                         std::string_view prefix) {
  std::map<std::string, int> stems;
  for (const fs::path& rig : rigs) ++stems[rig.stem().string()];
  std::vector<std::string> names;
  for (const fs::path& rig : rigs)
    names.push_back(std::string(prefix) + (stems[rig.stem().string()] > 1 ? rig.filename().string()
                                                                          : rig.stem().string()));
  return names;
}

}  // namespace ccm::reports
