#pragma once
// Line plots as SVG through gnuplot (Debian gnuplot-nox, `set terminal svg`): a real plotting
// tool, and SVG needs no script or network, so the HTML report works offline from disk.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ccm::reports {

struct PlotSeries {
  std::string label;
  std::vector<std::pair<double, std::optional<double>>> points;  // empty y: a gap
  bool dashed = false;  // a dashed black line without points (the reference)
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  bool log_y = false;
  std::vector<PlotSeries> series;
  std::filesystem::path output;  // the SVG file
};

bool gnuplot_available();

// Renders all plots with one gnuplot process (one start-up for a whole report). Throws
// InputError when gnuplot is missing (naming the Debian package) or fails.
void write_svg_plots(const std::vector<PlotSpec>& plots, const std::filesystem::path& work_dir);

}  // namespace ccm::reports
