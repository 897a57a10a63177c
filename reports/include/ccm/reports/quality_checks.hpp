#pragma once
// The pass/fail checks of a report (summary table and junit.xml): per scene x method, over
// every frame of every animation, against the scenario's [checks] thresholds.
#include <ccm/reports/report.hpp>
#include <ccm/reports/scenario.hpp>
#include <vector>

namespace ccm::reports {

// Checks: "finite" (no NaN/inf vertex), "volume" (worst |volume_ratio - 1|),
// "self_intersections" (frames with any intersecting pair), "distance_to_reference" (worst
// rms_to_reference). A check whose metric is null in every frame is skipped, with the reason.
// "frames" fails when any frame failed (a stage threw), naming each; it is never skipped,
// so a failure cannot hide behind checks that only see the frames that completed.
std::vector<CheckRecord> evaluate_checks(const Report& report, const CheckSettings& settings);

}  // namespace ccm::reports
