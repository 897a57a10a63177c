#pragma once
// report.json: writing, reading back (for compare and baselines) and checking it against the
// shipped JSON schema (reports/schema/report.schema.json).
#include <ccm/core/errors.hpp>
#include <ccm/reports/report.hpp>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ccm::reports {

// A report folder or report.json that cannot be used: missing, malformed, wrong schema.
struct ReportError : InputError {
  using InputError::InputError;
};

std::string report_to_json_text(const Report& report);
// Throws ReportError naming `source` on malformed JSON or a schema violation.
Report report_from_json_text(std::string_view text, const std::string& source);
// Reads <folder>/report.json; refuses failed runs. Throws ReportError.
Report read_report_folder(const std::filesystem::path& folder);

// The schema shipped with the suite (compiled in).
std::string_view report_schema_text();
// Checks a JSON document against the report schema; returns every violation as
// "json/pointer: problem" (empty when valid). Supports the subset of JSON Schema the shipped
// schema uses: type, required, properties, additionalProperties, items, enum, minimum, const.
std::vector<std::string> validate_against_report_schema(std::string_view json_text);

}  // namespace ccm::reports
