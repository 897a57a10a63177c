// A small JSON Schema checker for the subset the shipped report schema uses. Written here
// instead of pulling in a validator library because Debian 12 packages none for C++, and the
// subset (type, const, enum, required, properties, additionalProperties, items, minimum) is
// small enough to check by hand and test.
#include <fmt/format.h>

#include <ccm/reports/report_json.hpp>
#include <ccm_reports_embedded_texts.hpp>
#include <nlohmann/json.hpp>

namespace ccm::reports {
namespace {

using nlohmann::json;

bool has_type(const json& value, const std::string& type) {
  if (type == "object") return value.is_object();
  if (type == "array") return value.is_array();
  if (type == "string") return value.is_string();
  if (type == "integer") return value.is_number_integer();
  if (type == "number") return value.is_number();
  if (type == "boolean") return value.is_boolean();
  if (type == "null") return value.is_null();
  return false;
}

void check(const json& schema, const json& value, const std::string& pointer,
           std::vector<std::string>& problems) {
  const std::string where = pointer.empty() ? "/" : pointer;
  if (auto it = schema.find("type"); it != schema.end()) {
    bool ok = false;
    if (it->is_string()) {
      ok = has_type(value, it->get<std::string>());
    } else {
      for (const json& type : *it) ok = ok || has_type(value, type.get<std::string>());
    }
    if (!ok) {
      problems.push_back(
          fmt::format("{}: expected type {}, got {}", where, it->dump(), value.type_name()));
      return;
    }
  }
  if (auto it = schema.find("const"); it != schema.end() && value != *it)
    problems.push_back(fmt::format("{}: expected {}, got {}", where, it->dump(), value.dump()));
  if (auto it = schema.find("enum"); it != schema.end()) {
    if (std::find(it->begin(), it->end(), value) == it->end())
      problems.push_back(fmt::format("{}: {} is not one of {}", where, value.dump(), it->dump()));
  }
  if (auto it = schema.find("minimum"); it != schema.end() && value.is_number()) {
    if (value.get<double>() < it->get<double>())
      problems.push_back(
          fmt::format("{}: {} is below the minimum {}", where, value.dump(), it->dump()));
  }
  if (value.is_object()) {
    if (auto it = schema.find("required"); it != schema.end()) {
      for (const json& key : *it)
        if (!value.contains(key.get<std::string>()))
          problems.push_back(fmt::format("{}: missing required key {}", where, key.dump()));
    }
    const json* properties = schema.contains("properties") ? &schema["properties"] : nullptr;
    const json* additional =
        schema.contains("additionalProperties") ? &schema["additionalProperties"] : nullptr;
    for (auto item = value.begin(); item != value.end(); ++item) {
      const std::string child = pointer + "/" + item.key();
      if (properties && properties->contains(item.key())) {
        check((*properties)[item.key()], item.value(), child, problems);
      } else if (additional && additional->is_boolean()) {
        if (!additional->get<bool>())
          problems.push_back(fmt::format("{}: key not allowed by the schema", child));
      } else if (additional && additional->is_object()) {
        check(*additional, item.value(), child, problems);
      }
    }
  }
  if (value.is_array()) {
    if (auto it = schema.find("items"); it != schema.end()) {
      for (std::size_t i = 0; i < value.size(); ++i)
        check(*it, value[i], fmt::format("{}/{}", pointer, i), problems);
    }
  }
}

}  // namespace

std::string_view report_schema_text() {
  return embedded::kReportSchema;
}

std::vector<std::string> validate_against_report_schema(std::string_view json_text) {
  static const json schema = json::parse(embedded::kReportSchema);
  json document;
  try {
    document = json::parse(json_text);
  } catch (const json::parse_error& error) {
    return {fmt::format("not valid JSON: {}", error.what())};
  }
  std::vector<std::string> problems;
  check(schema, document, "", problems);
  return problems;
}

}  // namespace ccm::reports
