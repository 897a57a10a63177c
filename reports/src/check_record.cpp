#include <array>
#include <ccm/reports/check_record.hpp>
#include <utility>

namespace ccm::reports {
namespace {

constexpr std::array<std::pair<CheckOutcome, const char*>, 5> kOutcomeNames{{
    {CheckOutcome::kPass, "pass"},
    {CheckOutcome::kFail, "fail"},
    {CheckOutcome::kExpectedFailure, "xfail"},
    {CheckOutcome::kUnexpectedPass, "xpass"},
    {CheckOutcome::kSkipped, "skip"},
}};

constexpr std::array<std::pair<CheckKind, const char*>, 4> kKindNames{{
    {CheckKind::kClaim, "claim"},
    {CheckKind::kRelative, "relative"},
    {CheckKind::kAbsolute, "absolute"},
    {CheckKind::kIntegrity, "integrity"},
}};

template <typename Enum, std::size_t N>
const char* name_of(const std::array<std::pair<Enum, const char*>, N>& names, Enum value) {
  for (const auto& [candidate, name] : names)
    if (candidate == value) return name;
  return "?";
}

template <typename Enum, std::size_t N>
std::optional<Enum> value_of(const std::array<std::pair<Enum, const char*>, N>& names,
                             std::string_view text) {
  for (const auto& [value, name] : names)
    if (text == name) return value;
  return std::nullopt;
}

}  // namespace

const char* to_string(CheckOutcome outcome) {
  return name_of(kOutcomeNames, outcome);
}
std::optional<CheckOutcome> check_outcome_from_string(std::string_view name) {
  return value_of(kOutcomeNames, name);
}
const char* to_string(CheckKind kind) {
  return name_of(kKindNames, kind);
}
std::optional<CheckKind> check_kind_from_string(std::string_view name) {
  return value_of(kKindNames, name);
}

}  // namespace ccm::reports
