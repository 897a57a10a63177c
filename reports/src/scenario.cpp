// Scenario files in TOML. toml++ was chosen over a YAML library because every parsed node
// carries its source region (file, line, column), which is exactly what "a scenario error
// names the file, line and key" needs, and TOML's types (integer vs float vs string) are
// explicit, so a wrong type is an error rather than a silent conversion.
//
// This file reads the top level; each table has its own file: scenario_scenes.cpp
// ([[scene]], [limits]), scenario_settings.cpp ([ccm], [samples], [reference], [psd],
// [images]), scenario_checks.cpp ([checks], [[claim]]), scenario_tolerances.cpp.
#include <fmt/format.h>

#include <ccm/reports/method_table.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm_reports_embedded_texts.hpp>
#include <fstream>
#include <set>
#include <sstream>

#include "scenario_reader.hpp"
#include "toml_text_check.hpp"

namespace ccm::reports {
namespace detail {

toml::table parse_toml(std::string_view text, const std::string& source) {
  detail::check_toml_characters(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& error) {
    throw ScenarioError(fmt::format("{}: {}", where(source, error.source()), error.description()));
  }
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open the scenario file", path.string()));
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad())
    throw ScenarioError(fmt::format("{}: cannot read the scenario file", path.string()));
  return contents.str();
}

}  // namespace detail

namespace {

using detail::require;
using detail::TableReader;

// `methods = [...]`: known methods, each once (all of them when absent).
std::vector<std::string> read_methods(TableReader& reader) {
  std::vector<std::string> methods = known_methods();
  reader.get_strings("methods", methods);
  require(reader, "methods", !methods.empty(), "must not be empty");
  std::set<std::string> seen;
  for (const std::string& method : methods) {
    require(reader, "methods", find_method(method) != nullptr,
            fmt::format("'{}' is not a method ({})", method, method_name_list()));
    require(reader, "methods", seen.insert(method).second,
            fmt::format("'{}' is listed twice", method));
  }
  return methods;
}

// The settings tables, each optional; [reference] is checked against the scenes.
void read_settings(TableReader& reader, Scenario& scenario) {
  const std::string& source = reader.source();
  if (const toml::table* ccm = reader.get_table("ccm"))
    detail::read_ccm(*ccm, source, scenario.ccm);
  if (const toml::table* samples = reader.get_table("samples"))
    detail::read_samples(*samples, source, scenario.samples);
  if (const toml::table* reference = reader.get_table("reference"))
    detail::read_reference(*reference, source, scenario.scenes, scenario.reference);
  if (const toml::table* psd = reader.get_table("psd"))
    detail::read_psd(*psd, source, scenario.psd);
  if (const toml::table* cor = reader.get_table("cor"))
    detail::read_cor(*cor, source, scenario.cor);
  if (const toml::table* ddm = reader.get_table("ddm"))
    detail::read_ddm(*ddm, source, scenario.ddm);
  if (const toml::table* images = reader.get_table("images"))
    detail::read_images(*images, source, scenario.images);
}

// [checks], [[claim]] (ids unique) and [tolerances]: what judges the run.
void read_judgement(TableReader& reader, Scenario& scenario) {
  const std::string& source = reader.source();
  if (const toml::table* checks = reader.get_table("checks"))
    detail::read_checks(*checks, source, scenario.checks);
  if (const toml::array* claims = reader.get_array_of_tables("claim")) {
    std::set<std::string> ids;
    for (std::size_t i = 0; i < claims->size(); ++i) {
      scenario.claims.push_back(detail::read_claim(*(*claims)[i].as_table(), i, source));
      TableReader item(*(*claims)[i].as_table(), fmt::format("claim[{}]", i), source);
      require(item, "id", ids.insert(scenario.claims.back().id).second,
              fmt::format("'{}' is used by an earlier claim", scenario.claims.back().id));
    }
  }
  if (const toml::table* tolerances = reader.get_table("tolerances"))
    scenario.tolerances = detail::read_tolerances(*tolerances, "tolerances", source, {});
}

}  // namespace

const std::vector<std::string>& known_methods() {
  return method_names();
}

Scenario parse_scenario(std::string_view text, const std::string& source) {
  const toml::table root = detail::parse_toml(text, source);
  TableReader reader(root, "", source);
  Scenario scenario;
  scenario.source = source;
  scenario.text = std::string(text);
  scenario.name = "unnamed";
  reader.get_string("name", scenario.name);
  scenario.methods = read_methods(reader);
  // [limits] first: it bounds the scenes' size.
  const double max_run_bytes = detail::read_max_run_bytes(reader);
  scenario.scenes = detail::read_scenes(reader, scenario.methods.size(), max_run_bytes);
  if (scenario.scenes.empty()) reader.fail_here("no [[scene]] defined");
  read_settings(reader, scenario);
  read_judgement(reader, scenario);
  reader.reject_unknown_keys();
  return scenario;
}

Scenario load_scenario(const std::filesystem::path& path) {
  return parse_scenario(detail::read_file(path), path.string());
}

std::string_view default_scenario_text() {
  return embedded::kDefaultScenario;
}

Scenario default_scenario() {
  return parse_scenario(embedded::kDefaultScenario, std::string(kBuiltInSource));
}

}  // namespace ccm::reports
