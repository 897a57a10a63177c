#pragma once
// The claims of the paper (and those the suite adds) as comparative checks on a run's own
// numbers: one CheckRecord of kind kClaim per claim and scene, holding (kPass) or not (kFail)
// with the measured values and the margin in its message. A claim is never an expected
// failure; it is skipped only when a method it names was not run or its metric is null.
#include <ccm/reports/report.hpp>
#include <ccm/reports/scenario.hpp>
#include <vector>

namespace ccm::reports {

std::vector<CheckRecord> evaluate_claims(const Report& report,
                                         const std::vector<ClaimSpec>& claims);

}  // namespace ccm::reports
