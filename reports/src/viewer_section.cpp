#include "viewer_section.hpp"

#include <fmt/format.h>

#include <ccm/reports/markup_escape.hpp>
#include <nlohmann/json.hpp>

namespace ccm::reports::detail {

std::string viewer_section(const Report& report) {
  if (report.viewers.empty()) return {};
  nlohmann::json animations = nlohmann::json::array();
  for (const ViewerRecord& viewer : report.viewers)
    animations.push_back({{"key", viewer.scene + "/" + viewer.animation}, {"src", viewer.path}});
  std::string html;
  html +=
      "<h2 id=\"viewer3d\">3D viewer</h2>\n"
      "<p>Two methods (or a method and the reference) side by side under one camera: drag to "
      "orbit, wheel to zoom, right-drag to pan; the slider moves through the poses; "
      "self-intersecting faces are magenta. Link a state with the address's fragment, e.g. "
      "<code>#view3d=cylinder/bend&amp;frame=3&amp;left=lbs&amp;right=ccm</code>.</p>\n";
  html += fmt::format("<div id=\"ccm-viewer\" data-animations=\"{}\">\n",
                      markup_escape(animations.dump()));
  html +=
      "<p><label>animation <select id=\"ccm-viewer-animation\"></select></label> "
      "<label>left <select id=\"ccm-viewer-left\"></select></label> "
      "<label>right <select id=\"ccm-viewer-right\"></select></label> "
      "<label>pose <input id=\"ccm-viewer-frame\" type=\"range\" min=\"0\" max=\"0\" step=\"1\" "
      "value=\"0\"></label> <span id=\"ccm-viewer-frame-label\"></span> "
      "<label><input id=\"ccm-viewer-si\" type=\"checkbox\" checked> self-intersections</label> "
      "<span id=\"ccm-viewer-message\"></span></p>\n"
      "<canvas id=\"ccm-viewer-canvas\" width=\"960\" height=\"420\" style=\"width:960px;"
      "height:420px;border:1px solid #ddd\"></canvas>\n"
      "<p><span id=\"ccm-viewer-caption-left\" style=\"display:inline-block;width:480px\">"
      "</span><span id=\"ccm-viewer-caption-right\"></span></p>\n</div>\n";
  // Errors of any script on the page are counted on <body> (tests read data-viewer-errors).
  html +=
      "<script>(function () { var n = 0; function count() { document.body.setAttribute("
      "'data-viewer-errors', String(++n)); } window.addEventListener('error', count, true); "
      "var error = console.error; console.error = function () { count(); return "
      "error.apply(console, arguments); }; })();</script>\n"
      "<script src=\"viewer/three.min.js\"></script>\n"
      "<script src=\"viewer/OrbitControls.js\"></script>\n"
      "<script src=\"viewer/ccm_viewer.js\"></script>\n";
  return html;
}

}  // namespace ccm::reports::detail
