#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/reports/bench_results.hpp>
#include <ccm/reports/scenario.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

namespace ccm::reports {
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, separator)) parts.push_back(part);
  return parts;
}

double seconds_per_unit(const std::string& unit) {
  if (unit == "ns") return 1e-9;
  if (unit == "us") return 1e-6;
  if (unit == "ms") return 1e-3;
  return 1.0;
}

}  // namespace

std::vector<BenchPoint> read_deformer_throughput(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the benchmark file", path.string()));
  std::ostringstream contents;
  contents << in.rdbuf();
  // Google Benchmark writes non-finite counters as bare NaN / inf, which JSON does not allow:
  // read them as null (they are never the throughput we plot).
  const std::string text = std::regex_replace(
      contents.str(), std::regex(R"re(:\s*-?(nan|NaN|inf|Inf|Infinity)\b)re"), ": null");
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& error) {  // also numbers that overflow a double
    throw InputError(fmt::format("{}: not valid JSON ({})", path.string(), error.what()));
  }
  if (!root.is_object() || !root.contains("benchmarks") || !root["benchmarks"].is_array())
    throw InputError(
        fmt::format("{}: not Google Benchmark JSON (no \"benchmarks\" array)", path.string()));
  std::vector<BenchPoint> points;
  std::map<std::pair<std::string, double>, std::vector<double>> repetitions;
  try {
    for (const nlohmann::json& entry : root["benchmarks"]) {
      if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string()) continue;
      if (entry.value("run_type", "iteration") != "iteration") continue;
      if (entry.value("error_occurred", false)) continue;
      const std::vector<std::string> parts = split(entry["name"].get<std::string>(), '/');
      std::string method, threads;
      double vertices = 0.0;
      for (const std::string& part : parts) {
        const auto& known = known_methods();
        if (method.empty() && std::find(known.begin(), known.end(), part) != known.end())
          method = part;
        if (part.rfind("tbb_threads:", 0) == 0) threads = part.substr(12);
        if (part.rfind("vertices:", 0) == 0) vertices = std::atof(part.c_str() + 9);
      }
      if (method.empty()) continue;
      if (entry.contains("vertices") && entry["vertices"].is_number())
        vertices = entry["vertices"].get<double>();
      if (vertices <= 0.0 && !parts.empty()) {
        const std::string& last = parts.back() == "real_time" && parts.size() > 1
                                      ? parts[parts.size() - 2]
                                      : parts.back();
        if (!last.empty() && std::all_of(last.begin(), last.end(), ::isdigit))
          vertices = std::atof(last.c_str());
      }
      if (!(vertices > 0.0) || !std::isfinite(vertices)) continue;
      double throughput = 0.0;
      if (entry.contains("items_per_second") && entry["items_per_second"].is_number()) {
        throughput = entry["items_per_second"].get<double>();
      } else if (entry.contains("real_time") && entry["real_time"].is_number()) {
        const double seconds =
            entry["real_time"].get<double>() * seconds_per_unit(entry.value("time_unit", "ns"));
        if (seconds > 0.0) throughput = vertices / seconds;
      }
      if (!(throughput > 0.0) || !std::isfinite(throughput)) continue;
      const std::string label =
          threads.empty() ? method : fmt::format("{} ({} threads)", method, threads);
      repetitions[{label, vertices}].push_back(throughput);
    }
  } catch (const nlohmann::json::exception& error) {
    // A field of the wrong kind ("run_type": 3): the file is bad, not the suite.
    throw InputError(
        fmt::format("{}: not Google Benchmark JSON ({})", path.string(), error.what()));
  }
  // Repeated runs of one benchmark (--benchmark_repetitions) become one point: the median.
  for (auto& [key, values] : repetitions) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    const double median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
    points.push_back({key.first, key.second, median});
  }
  if (points.empty())
    throw InputError(fmt::format(
        "{}: no deformer benchmark (names with lbs/dqs/psd/ccm and a vertex count) found",
        path.string()));
  return points;
}

}  // namespace ccm::reports
