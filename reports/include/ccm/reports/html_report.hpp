#pragma once
// index.html of a report folder: one self-contained page that works opened from disk with no
// network (inline CSS and a few lines of inline script, images and SVG plots by relative
// path): the summary table with pass/fail, the plots, the contact sheets, every frame's
// image on click, and the comparison with a baseline when `compare` ran.
#include <ccm/reports/report.hpp>
#include <ccm/reports/report_comparison.hpp>
#include <string>

namespace ccm::reports {

std::string render_html_report(const Report& report, const ComparisonResult* comparison = nullptr);

}  // namespace ccm::reports
