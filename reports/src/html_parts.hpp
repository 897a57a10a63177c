#pragma once
// The parts of index.html (html_report.cpp builds the page): the text helpers every part
// escapes and formats with, and the sections of their own files. (internal)
#include <ccm/reports/check_record.hpp>
#include <ccm/reports/report.hpp>
#include <ccm/reports/report_comparison.hpp>
#include <optional>
#include <string>

namespace ccm::reports::detail {

// Text for element content and quoted attributes (markup_escape.hpp).
std::string escape(const std::string& text);
// A relative path for a src/href attribute: the characters URLs reserve escaped, then the text.
std::string url(const std::string& path);
// A metric's value with `precision` significant digits, "n/a" when it has none.
std::string number(const std::optional<double>& value, int precision = 4);
// The CSS class and the words of a check's outcome.
const char* css_class(CheckOutcome outcome);
const char* outcome_text(CheckOutcome outcome);

// The summary: the paper's claims, a table of scene x method, then every other check
// (html_summary.cpp).
void summary_section(std::string& html, const Report& report);
// The comparison with a baseline: presence, verdicts, failed frames, metrics and images that
// changed (html_comparison.cpp).
void comparison_section(std::string& html, const ComparisonResult& comparison);

}  // namespace ccm::reports::detail
