#pragma once
// One verdict of a report: a claim of the paper, a limit relative to the reference or to
// another method, an absolute limit, or an integrity check (every frame completed, every
// vertex finite). Evaluated on the run's own numbers; the message carries the measured values.
#include <optional>
#include <string>
#include <string_view>

namespace ccm::reports {

// What a check concluded. The two "expected" outcomes exist only for a check the scenario
// lists under [[checks.expected]] (a known limitation, with its reason); a claim never is.
enum class CheckOutcome {
  kPass,
  kFail,
  kExpectedFailure,  // failed as the scenario says it should ("xfail", amber)
  kUnexpectedPass,   // listed as expected to fail but passed ("xpass"): the limitation is gone
  kSkipped,          // the numbers it needs were not measured (a method not run, a null metric)
};
// "pass", "fail", "xfail", "xpass", "skip".
const char* to_string(CheckOutcome outcome);
std::optional<CheckOutcome> check_outcome_from_string(std::string_view name);

enum class CheckKind {
  kClaim,      // a statement of the paper (or the suite), comparing methods on this run
  kRelative,   // a limit relative to the reference or to another method
  kAbsolute,   // a fixed limit
  kIntegrity,  // frames completed, vertices finite
};
// "claim", "relative", "absolute", "integrity".
const char* to_string(CheckKind kind);
std::optional<CheckKind> check_kind_from_string(std::string_view name);

struct CheckRecord {
  std::string scene;
  std::string method;  // a claim: the methods it is about, "psd, ccm"
  std::string check;   // the check's or claim's id: "volume", "volume_kept", ...
  CheckKind kind = CheckKind::kAbsolute;
  CheckOutcome outcome = CheckOutcome::kPass;
  std::string message;    // the measured values and the limit
  std::string statement;  // a claim's sentence ("PSD and CCM do not show LBS's volume loss")
  std::string range;      // the frames looked at: "bend 30-120 deg", "all frames"
  // By how much the check holds (>= 0) or fails (< 0), in the unit of its limit; none when
  // skipped or when the check has no scalar limit.
  std::optional<double> margin;
  std::string expected_reason;  // why the scenario expects it to fail (xfail / xpass)

  // An outcome a gate must stop on: a failure nobody expected, or an expected failure that
  // went away (the expectation is stale, like pytest's strict XPASS).
  bool unexpected() const {
    return outcome == CheckOutcome::kFail || outcome == CheckOutcome::kUnexpectedPass;
  }
  bool skipped() const { return outcome == CheckOutcome::kSkipped; }
};

}  // namespace ccm::reports
