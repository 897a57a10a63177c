// [tolerances]: how far a metric may move before `compare` calls it a regression, in which
// direction it improves, and idiff's image thresholds.
#include <fmt/format.h>

#include "scenario_reader.hpp"

namespace ccm::reports {
namespace detail {
namespace {

Better parse_better(TableReader& reader, const std::string& text) {
  if (text == "lower") return Better::kLower;
  if (text == "higher") return Better::kHigher;
  if (text == "closer_to_one") return Better::kCloserToOne;
  if (text == "equal") return Better::kEqual;
  reader.fail(*reader.find("better"), reader.key_path("better"),
              fmt::format("'{}' is not one of lower, higher, closer_to_one, equal", text));
}

}  // namespace

Tolerances read_tolerances(const toml::table& table, const std::string& path,
                           const std::string& source, Tolerances tolerances) {
  TableReader reader(table, path, source);
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    const toml::table* sub = reader.get_table(name);
    TableReader item(*sub, reader.key_path(name), source);
    if (name == "images") {
      ImageTolerance& images = tolerances.images;
      item.get_double("fail", images.fail);
      item.get_double("fail_percent", images.fail_percent);
      item.get_double("hard_fail", images.hard_fail);
      item.get_double("warn", images.warn);
      require(item, "fail", images.fail >= 0.0, "must be >= 0");
      require(item, "fail_percent", images.fail_percent >= 0.0 && images.fail_percent <= 100.0,
              "must lie in [0, 100]");
      require(item, "hard_fail", images.hard_fail >= images.fail, "must be >= fail");
      require(item, "warn", images.warn >= 0.0 && images.warn <= images.fail,
              "must lie in [0, fail]");
    } else {
      MetricTolerance tolerance =
          tolerances.metrics.count(name) ? tolerances.metrics[name] : MetricTolerance{};
      item.get_double("abs", tolerance.absolute);
      item.get_double("rel", tolerance.relative);
      std::string better;
      if (item.get_string("better", better)) tolerance.better = parse_better(item, better);
      require(item, "abs", tolerance.absolute >= 0.0, "must be >= 0");
      require(item, "rel", tolerance.relative >= 0.0, "must be >= 0");
      tolerances.metrics[name] = tolerance;
    }
    item.reject_unknown_keys();
  }
  return tolerances;
}

}  // namespace detail

const char* to_string(Better better) {
  switch (better) {
    case Better::kLower:
      return "lower";
    case Better::kHigher:
      return "higher";
    case Better::kCloserToOne:
      return "closer_to_one";
    case Better::kEqual:
      return "equal";
  }
  return "equal";
}

Tolerances load_tolerances(const std::filesystem::path& path) {
  const std::string source = path.string();
  const toml::table root = detail::parse_toml(detail::read_file(path), source);
  detail::TableReader reader(root, "", source);
  const toml::table* table = reader.get_table("tolerances");
  if (!table) reader.fail_here("no [tolerances] table");
  Tolerances tolerances = detail::read_tolerances(*table, "tolerances", source, {});
  reader.reject_unknown_keys();
  return tolerances;
}

}  // namespace ccm::reports
