#pragma once
// The limit checks of a report (summary table and junit.xml): per scene x method, over the
// frames of each check's range, against the scenario's [checks]. The claims of the paper are
// in paper_claims.hpp.
#include <ccm/reports/report.hpp>
#include <ccm/reports/scenario.hpp>
#include <vector>

namespace ccm::reports {

// Per scene x method, in report order:
//  integrity: "frames" (fails when a stage of any frame threw, naming each; never skipped, so
//    a failure cannot hide behind checks that only see the frames that completed) and
//    "finite" (no NaN/inf vertex);
//  absolute: "volume" (worst |volume_ratio - 1|), "self_intersection_frames" (frames with any
//    self-intersecting pair);
//  relative: "distance_to_reference" (worst surface_distance_rms, the shape distance),
//    "volume_loss_vs_lbs" (worst volume loss as a fraction of LBS's worst over the same frames;
//    not for LBS itself),
//    "self_intersections_vs_reference" (worst pairs beyond reference_self_intersections).
// A limit check runs only when its `max` is set. One whose metric is null in every frame of
// its range is skipped, with the reason. Then the scenario's expected failures turn a
// matching failure into kExpectedFailure and a matching pass into kUnexpectedPass.
std::vector<CheckRecord> evaluate_checks(const Report& report, const CheckSettings& settings);

// Counts of each outcome, and the one-line verdict the command line prints:
// "38 pass, 2 expected failures (xfail), 0 unexpected".
struct CheckTally {
  std::size_t pass = 0, fail = 0, xfail = 0, xpass = 0, skipped = 0;
  std::size_t unexpected() const { return fail + xpass; }
  std::size_t total() const { return pass + fail + xfail + xpass + skipped; }
};
CheckTally tally_checks(const std::vector<CheckRecord>& checks);

}  // namespace ccm::reports
