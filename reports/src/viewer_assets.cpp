#include "viewer_assets.hpp"

#include <fmt/format.h>

#include <ccm/util/atomic_file.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace ccm::reports::detail {

namespace fs = std::filesystem;

fs::path three_js_folder() {
  if (const char* dir = std::getenv("CCM_THREE_JS_DIR"); dir && *dir) return dir;
  return "/usr/share/javascript/three";
}

std::string install_viewer_scripts(const fs::path& folder) {
  const fs::path three = three_js_folder();
  const std::pair<fs::path, const char*> copies[] = {
      {three / "three.min.js", "three.min.js"},
      {three / "examples/js/controls/OrbitControls.js", "OrbitControls.js"}};
  for (const auto& [source, name] : copies) {
    std::ifstream in(source, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in || text.str().empty())
      return fmt::format("{} cannot be read (install libjs-three: scripts/install-deps.sh)",
                         source.string());
    write_text_atomically(folder / "viewer" / name, text.str(), Overwrite::kYes);
  }
  write_text_atomically(folder / "viewer/ccm_viewer.js", viewer_script(), Overwrite::kYes);
  return {};
}

}  // namespace ccm::reports::detail
