#pragma once
// The report's plots: each metric against the pose angle, one line per method, per scene and
// animation; and, with --bench, deformer throughput against mesh size (log-log).
#include <ccm/reports/report.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace ccm::reports {

// The metrics plotted, in page order.
const std::vector<std::string>& plotted_metrics();

// Writes plots/<scene>_<animation>_<metric>.svg below `folder` and records their paths in
// report.plots (and report.bench_plot when report.bench is not empty). Throws InputError
// when gnuplot is missing or fails.
void write_report_plots(Report& report, const std::filesystem::path& folder);

}  // namespace ccm::reports
