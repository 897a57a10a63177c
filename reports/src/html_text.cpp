// The text helpers every part of index.html escapes and formats with (html_parts.hpp).
#include <fmt/format.h>

#include <ccm/reports/markup_escape.hpp>

#include "html_parts.hpp"

namespace ccm::reports::detail {

std::string escape(const std::string& text) {
  return markup_escape(text);
}

std::string url(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == '+')
      out += "%2B";
    else if (c == ' ')
      out += "%20";
    else if (c == '#')
      out += "%23";
    else if (c == '?')
      out += "%3F";
    else if (c == '%')
      out += "%25";
    else
      out += c;
  }
  return escape(out);
}

std::string number(const std::optional<double>& value, int precision) {
  if (!value) return "n/a";
  return fmt::format("{:.{}g}", *value, precision);
}

const char* css_class(CheckOutcome outcome) {
  switch (outcome) {
    case CheckOutcome::kPass:
      return "pass";
    case CheckOutcome::kFail:
      return "fail";
    case CheckOutcome::kExpectedFailure:
      return "xfail";
    case CheckOutcome::kUnexpectedPass:
      return "xpass";
    case CheckOutcome::kSkipped:
      return "skip";
  }
  return "";
}

const char* outcome_text(CheckOutcome outcome) {
  switch (outcome) {
    case CheckOutcome::kPass:
      return "pass";
    case CheckOutcome::kFail:
      return "FAIL";
    case CheckOutcome::kExpectedFailure:
      return "expected failure";
    case CheckOutcome::kUnexpectedPass:
      return "UNEXPECTED PASS";
    case CheckOutcome::kSkipped:
      return "skipped";
  }
  return "";
}

}  // namespace ccm::reports::detail
