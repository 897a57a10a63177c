#pragma once
// index.html's 3D viewer section: the controls, the canvas and the scripts of viewer/ (all
// relative links), or nothing when the run wrote no viewer data. (internal)
#include <ccm/reports/report.hpp>
#include <string>

namespace ccm::reports::detail {

std::string viewer_section(const Report& report);

}  // namespace ccm::reports::detail
