#pragma once
// The scenario parser's reading of one TOML table (internal to the scenario_*.cpp files):
// typed getters that name the file, line and key of a wrong value, and the refusal of keys
// nobody read, so a typo is never ignored silently.
#include <fmt/format.h>
#include <toml++/toml.h>

#include <ccm/reports/scenario.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace ccm::reports::detail {

inline std::string where(const std::string& source, const toml::source_region& region) {
  if (region.begin.line == 0) return source;
  return fmt::format("{}:{}:{}", source, region.begin.line, region.begin.column);
}

// Reads one TOML table, remembering which keys were consumed so that unknown keys are
// reported (a typo must never be ignored silently).
class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, const std::string& source)
      : table_(table), path_(std::move(path)), source_(source) {}

  [[noreturn]] void fail(const toml::node& node, const std::string& key,
                         const std::string& problem) const {
    throw ScenarioError(
        fmt::format("{}: key '{}': {}", where(source_, node.source()), key, problem));
  }
  [[noreturn]] void fail_here(const std::string& problem) const {
    throw ScenarioError(fmt::format("{}: {}{}", where(source_, table_.source()),
                                    path_.empty() ? "" : fmt::format("table '{}': ", path_),
                                    problem));
  }

  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  }

  const toml::node* find(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }

  bool get_double(std::string_view key, double& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    if (auto v = node->value_exact<double>()) {
      out = *v;
    } else if (auto i = node->value_exact<int64_t>()) {
      out = static_cast<double>(*i);
    } else {
      fail(*node, key_path(key), fmt::format("expected a number, got {}", type_name(*node)));
    }
    if (!std::isfinite(out)) fail(*node, key_path(key), "must be finite");
    return true;
  }

  bool get_int(std::string_view key, int& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    auto v = node->value_exact<int64_t>();
    if (!v)
      fail(*node, key_path(key), fmt::format("expected an integer, got {}", type_name(*node)));
    if (*v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
      fail(*node, key_path(key), "integer out of range");
    out = static_cast<int>(*v);
    return true;
  }

  bool get_string(std::string_view key, std::string& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    auto v = node->value_exact<std::string>();
    if (!v) fail(*node, key_path(key), fmt::format("expected a string, got {}", type_name(*node)));
    out = *v;
    return true;
  }

  bool get_bool(std::string_view key, bool& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    auto v = node->value_exact<bool>();
    if (!v) fail(*node, key_path(key), fmt::format("expected a boolean, got {}", type_name(*node)));
    out = *v;
    return true;
  }

  bool get_strings(std::string_view key, std::vector<std::string>& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    const toml::array* array = node->as_array();
    if (!array)
      fail(*node, key_path(key),
           fmt::format("expected an array of strings, got {}", type_name(*node)));
    out.clear();
    for (std::size_t i = 0; i < array->size(); ++i) {
      auto v = (*array)[i].value_exact<std::string>();
      if (!v)
        fail((*array)[i], fmt::format("{}[{}]", key_path(key), i),
             fmt::format("expected a string, got {}", type_name((*array)[i])));
      out.push_back(*v);
    }
    return true;
  }

  bool get_doubles(std::string_view key, std::vector<double>& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    const toml::array* array = node->as_array();
    if (!array)
      fail(*node, key_path(key),
           fmt::format("expected an array of numbers, got {}", type_name(*node)));
    out.clear();
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& item = (*array)[i];
      if (auto d = item.value_exact<double>()) {
        out.push_back(*d);
      } else if (auto n = item.value_exact<int64_t>()) {
        out.push_back(static_cast<double>(*n));
      } else {
        fail(item, fmt::format("{}[{}]", key_path(key), i),
             fmt::format("expected a number, got {}", type_name(item)));
      }
    }
    return true;
  }

  const toml::table* get_table(std::string_view key) {
    const toml::node* node = find(key);
    if (!node) return nullptr;
    const toml::table* table = node->as_table();
    if (!table)
      fail(*node, key_path(key), fmt::format("expected a table, got {}", type_name(*node)));
    return table;
  }

  const toml::array* get_array_of_tables(std::string_view key) {
    const toml::node* node = find(key);
    if (!node) return nullptr;
    const toml::array* array = node->as_array();
    if (!array || !array->is_array_of_tables())
      fail(*node, key_path(key),
           fmt::format("expected an array of tables ([[{}]]), got {}", key, type_name(*node)));
    return array;
  }

  // Call last: every key not consumed is an error.
  void reject_unknown_keys() const {
    for (auto&& [key, node] : table_) {
      if (!used_.count(std::string(key.str())))
        throw ScenarioError(fmt::format("{}: key '{}': unknown key", where(source_, key.source()),
                                        key_path(key.str())));
    }
  }

  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }

 private:
  static std::string type_name(const toml::node& node) {
    switch (node.type()) {
      case toml::node_type::table:
        return "a table";
      case toml::node_type::array:
        return "an array";
      case toml::node_type::string:
        return "a string";
      case toml::node_type::integer:
        return "an integer";
      case toml::node_type::floating_point:
        return "a float";
      case toml::node_type::boolean:
        return "a boolean";
      case toml::node_type::date:
        return "a date";
      case toml::node_type::time:
        return "a time";
      case toml::node_type::date_time:
        return "a date-time";
      default:
        return "nothing";
    }
  }

  const toml::table& table_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> used_;
};

// Range checks: an impossible value is an error at its own line.
inline void require(TableReader& reader, std::string_view key, bool ok,
                    const std::string& problem) {
  if (ok) return;
  const toml::node* node = reader.find(key);
  if (node) reader.fail(*node, reader.key_path(key), problem);
  reader.fail_here(fmt::format("key '{}': {}", reader.key_path(key), problem));
}

// A number key with its admissible range: read it (if present) and refuse a value outside
// the range at its own line. `problem` says what the range is, in the user's terms.
template <typename Number, typename InRange>
void read_in_range(TableReader& reader, std::string_view key, Number& value, InRange in_range,
                   const std::string& problem) {
  if constexpr (std::is_same_v<Number, int>)
    reader.get_int(key, value);
  else
    reader.get_double(key, value);
  require(reader, key, in_range(value), problem);
}

// A name key that must be one of an enum's names (the kernel's `*_from_string`): parsed
// here, once, so that the rest of the suite only sees the enum.
template <typename Enum>
void parse_choice(TableReader& reader, std::string_view key, const std::string& text,
                  std::optional<Enum> (*from_string)(std::string_view), Enum& out,
                  const std::string& problem) {
  const std::optional<Enum> parsed = from_string(text);
  require(reader, key, parsed.has_value(), problem);
  out = *parsed;
}

// A path written in the scenario, relative to the scenario file's folder (the built-in
// scenario's paths are relative to the working directory).
inline std::filesystem::path relative_to_scenario(const std::string& path,
                                                  const std::string& source) {
  std::filesystem::path result(path);
  if (result.is_relative() && source != kBuiltInSource)
    result = std::filesystem::path(source).parent_path() / result;
  return result;
}

// Each [section] or [[array]] of a scenario, read by its own file. Each throws ScenarioError.
// [limits] max_run_gib in bytes (kMaxRunBytes without it).
double read_max_run_bytes(TableReader& root);
// Every [[scene]], rig libraries expanded, each generated scene refused above
// `max_run_bytes` for a run of `methods` methods.
std::vector<SceneSpec> read_scenes(TableReader& root, std::size_t methods, double max_run_bytes);
void require_known_methods(TableReader& reader, std::string_view key,
                           const std::vector<std::string>& methods);
void read_checks(const toml::table& table, const std::string& source, CheckSettings& checks);
ClaimSpec read_claim(const toml::table& table, std::size_t index, const std::string& source);
Tolerances read_tolerances(const toml::table& table, const std::string& path,
                           const std::string& source, Tolerances tolerances);
void read_ccm(const toml::table& table, const std::string& source, CcmSettings& ccm);
void read_samples(const toml::table& table, const std::string& source, SampleSettings& samples);
void read_reference(const toml::table& table, const std::string& source,
                    const std::vector<SceneSpec>& scenes, ReferenceSettings& reference);
void read_psd(const toml::table& table, const std::string& source, PsdSettings& psd);
void read_cor(const toml::table& table, const std::string& source, CorParams& cor);
void read_ddm(const toml::table& table, const std::string& source, DdmParams& ddm);
void read_images(const toml::table& table, const std::string& source, ImageSettings& images);

// The TOML text parsed, or a ScenarioError at the syntax error; the file's text.
toml::table parse_toml(std::string_view text, const std::string& source);
std::string read_file(const std::filesystem::path& path);

}  // namespace ccm::reports::detail
