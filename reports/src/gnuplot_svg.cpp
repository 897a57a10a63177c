#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/reports/gnuplot_svg.hpp>
#include <ccm/util/atomic_file.hpp>
#include <cmath>
#include <cstdlib>

namespace ccm::reports {
namespace {

// gnuplot single-quoted strings cannot contain a single quote; titles and paths come from
// scene and method names, so replace rather than fail.
std::string quoted(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (c == '\'') c = '`';
  return "'" + out + "'";
}

std::string number(double value) {
  return fmt::format("{:.17g}", value);
}

}  // namespace

bool gnuplot_available() {
  return std::system("gnuplot --version >/dev/null 2>&1") == 0;
}

void write_svg_plots(const std::vector<PlotSpec>& plots, const std::filesystem::path& work_dir) {
  if (plots.empty()) return;
  if (!gnuplot_available())
    throw InputError("gnuplot not found: install the Debian package gnuplot-nox to get plots");
  std::string script =
      "set terminal svg size 640,400 dynamic enhanced font 'DejaVu Sans,11' background rgb "
      "'white'\nset grid\nset key outside right top\nset datafile missing 'NaN'\n";
  for (std::size_t p = 0; p < plots.size(); ++p) {
    const PlotSpec& plot = plots[p];
    for (std::size_t s = 0; s < plot.series.size(); ++s) {
      script += fmt::format("$data_{}_{} << EOD\n", p, s);
      for (const auto& [x, y] : plot.series[s].points)
        script +=
            fmt::format("{} {}\n", number(x),
                        y && std::isfinite(*y) && (!plot.log_y || *y > 0.0) ? number(*y) : "NaN");
      script += "EOD\n";
    }
    script += fmt::format("set output {}\n", quoted(plot.output.string()));
    script +=
        fmt::format("set title {} noenhanced\nset xlabel {} noenhanced\nset ylabel {} noenhanced\n",
                    quoted(plot.title), quoted(plot.x_label), quoted(plot.y_label));
    script += plot.log_x ? "set logscale x\n" : "unset logscale x\n";
    script += plot.log_y ? "set logscale y\n" : "unset logscale y\n";
    script += "plot ";
    for (std::size_t s = 0; s < plot.series.size(); ++s)
      script += fmt::format(
          "{}$data_{}_{} using 1:2 with {} title {} noenhanced", s ? ", " : "", p, s,
          plot.series[s].dashed ? "lines dt 2 lw 2 lc rgb 'black'" : "linespoints lw 2 pt 7 ps 0.6",
          quoted(plot.series[s].label));
    script += "\nunset output\n";
  }
  const std::filesystem::path script_path = work_dir / "plots.gp";
  write_text_atomically(script_path, script, Overwrite::kYes);
  const std::filesystem::path log_path = work_dir / "plots.log";
  const int status = std::system(
      fmt::format("gnuplot {} >{} 2>&1", quoted(script_path.string()), quoted(log_path.string()))
          .c_str());
  if (status != 0)
    throw InputError(
        fmt::format("gnuplot failed on {} (see {})", script_path.string(), log_path.string()));
  std::error_code ec;
  std::filesystem::remove(script_path, ec);
  std::filesystem::remove(log_path, ec);
}

}  // namespace ccm::reports
