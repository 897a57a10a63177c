#include <fmt/format.h>

#include <algorithm>
#include <ccm/reports/frame_label.hpp>
#include <ccm/reports/gnuplot_svg.hpp>
#include <ccm/reports/metric_plots.hpp>
#include <ccm/reports/metric_table.hpp>
#include <map>

namespace ccm::reports {

const std::vector<std::string>& plotted_metrics() {
  static const std::vector<std::string> metrics = [] {
    std::vector<std::string> names;
    for (const FrameMetricInfo& info : frame_metric_table())
      if (info.plotted) names.emplace_back(info.name);
    names.emplace_back(metric::kFrameMs);
    return names;
  }();
  return metrics;
}

namespace {

// The reference's value of a plotted metric, where the report has one: its own figures, and 0
// for the distances to it. Nothing for metrics the reference is not measured by.
std::optional<double> reference_value(const FrameRecord& frame, const std::string& metric) {
  for (const FrameMetricInfo& info : frame_metric_table()) {
    if (info.name != metric) continue;
    if (info.distance_to_reference) {
      const auto it = frame.metrics.find(metric);
      return it != frame.metrics.end() && it->second ? std::optional(0.0) : std::nullopt;
    }
    if (info.reference_has_own) {
      const auto it = frame.metrics.find("reference_" + metric);
      return it == frame.metrics.end() ? std::nullopt : it->second;
    }
  }
  return std::nullopt;
}

}  // namespace

void write_report_plots(Report& report, const std::filesystem::path& folder) {
  std::vector<PlotSpec> plots;
  std::vector<std::pair<std::string, std::string>> groups;  // scene, animation in order
  for (const RunRecord& run : report.runs) {
    auto group = std::make_pair(run.scene, run.animation);
    if (std::find(groups.begin(), groups.end(), group) == groups.end()) groups.push_back(group);
  }
  std::filesystem::create_directories(folder / "plots");
  report.plots.clear();
  for (const auto& [scene, animation] : groups) {
    for (const std::string& metric : plotted_metrics()) {
      PlotSpec plot;
      std::string_view note;
      for (const FrameMetricInfo& info : frame_metric_table())
        if (info.name == metric) note = info.note;
      plot.title = note.empty() ? fmt::format("{} / {}: {}", scene, animation, metric)
                                : fmt::format("{} / {}: {} ({})", scene, animation, metric, note);
      // An imported clip is plotted against time: its frames all have angle 0.
      bool clip = false;
      for (const RunRecord& run : report.runs)
        if (run.scene == scene && run.animation == animation) clip = clip || is_clip(run);
      plot.x_label = clip ? std::string("time (s)") : fmt::format("{} angle (deg)", animation);
      plot.y_label = metric;
      bool any_value = false;
      for (const RunRecord& run : report.runs) {
        if (run.scene != scene || run.animation != animation) continue;
        PlotSeries series;
        series.label = run.method;
        for (const FrameRecord& frame : run.frames) {
          std::optional<double> value;
          if (metric == metric::kFrameMs) {
            value = frame.frame_ms;
          } else if (auto it = frame.metrics.find(metric); it != frame.metrics.end()) {
            value = it->second;
          }
          any_value = any_value || value.has_value();
          series.points.emplace_back(clip ? frame.time_s : frame.angle_deg, value);
        }
        plot.series.push_back(std::move(series));
      }
      // The reference, dashed, from the first run of the group (every run carries the same
      // reference figures); only when it has a value somewhere.
      for (const RunRecord& run : report.runs) {
        if (run.scene != scene || run.animation != animation) continue;
        PlotSeries reference{"reference", {}, true};
        bool any_reference = false;
        for (const FrameRecord& frame : run.frames) {
          const std::optional<double> value = reference_value(frame, metric);
          any_reference = any_reference || value.has_value();
          reference.points.emplace_back(clip ? frame.time_s : frame.angle_deg, value);
        }
        if (any_reference) plot.series.push_back(std::move(reference));
        break;
      }
      if (!any_value) continue;  // a metric nobody measured would be an empty picture
      const std::string relative = fmt::format("plots/{}_{}_{}.svg", scene, animation, metric);
      plot.output = folder / relative;
      plots.push_back(std::move(plot));
      report.plots.push_back(relative);
    }
  }
  if (!report.bench.empty()) {
    PlotSpec plot;
    plot.title = "deformer throughput";
    plot.x_label = "mesh size (vertices)";
    plot.y_label = "vertices / s";
    plot.log_x = plot.log_y = true;
    std::map<std::string, PlotSeries> by_method;
    for (const BenchPoint& point : report.bench) {
      PlotSeries& series = by_method[point.method];
      series.label = point.method;
      series.points.emplace_back(point.vertices, point.vertices_per_second);
    }
    for (auto& [method, series] : by_method) {
      std::sort(series.points.begin(), series.points.end(),
                [](const auto& a, const auto& b) { return a.first < b.first; });
      plot.series.push_back(std::move(series));
    }
    report.bench_plot = "plots/bench_throughput.svg";
    plot.output = folder / report.bench_plot;
    plots.push_back(std::move(plot));
  }
  write_svg_plots(plots, folder / "plots");
}

}  // namespace ccm::reports
