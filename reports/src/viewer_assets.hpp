#pragma once
// The scripts of index.html's 3D viewer, copied into the report folder (viewer/) so the report
// works offline and when moved: three.js and its OrbitControls from Debian's libjs-three
// (r111, scripts/install-deps.sh), and the viewer's own script. (internal)
#include <filesystem>
#include <string>
#include <string_view>

namespace ccm::reports::detail {

// Where libjs-three's files are: $CCM_THREE_JS_DIR when set, else /usr/share/javascript/three.
std::filesystem::path three_js_folder();

// Writes viewer/three.min.js, viewer/OrbitControls.js and viewer/ccm_viewer.js below `folder`
// (atomically each). Returns why not (three.js missing or unreadable), empty on success.
std::string install_viewer_scripts(const std::filesystem::path& folder);

// The viewer's own script (viewer_script.cpp).
std::string_view viewer_script();

}  // namespace ccm::reports::detail
