// Checks and claims on reports made by hand, where every verdict is known: each outcome
// (pass, fail, expected failure, unexpected pass, skip), each range, each claim kind, and the
// scenario keys that configure them.
#include <gtest/gtest.h>

#include <ccm/reports/paper_claims.hpp>
#include <ccm/reports/quality_checks.hpp>
#include <ccm/reports/report_comparison.hpp>
#include <ccm/reports/scenario.hpp>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using Metrics = std::map<std::string, double>;

// A sweep run: one frame per (angle, metrics).
RunRecord sweep(const std::string& scene, const std::string& method, const std::string& animation,
                const std::vector<std::pair<double, Metrics>>& frames,
                std::optional<std::size_t> sample_vertices = std::nullopt) {
  RunRecord run;
  run.scene = scene;
  run.method = method;
  run.animation = animation;
  run.sample_vertices = sample_vertices;
  int index = 0;
  for (const auto& [angle, metrics] : frames) {
    FrameRecord frame;
    frame.index = index++;
    frame.angle_deg = angle;
    frame.metrics["non_finite_vertices"] = 0.0;
    for (const auto& [name, value] : metrics) frame.metrics[name] = value;
    run.frames.push_back(frame);
  }
  return run;
}

// Volume ratios at 0, 60, 120 and 150 degrees.
RunRecord volumes(const std::string& method, std::array<double, 4> ratios,
                  const std::string& animation = "bend") {
  const std::array<double, 4> angles{0.0, 60.0, 120.0, 150.0};
  std::vector<std::pair<double, Metrics>> frames;
  for (int i = 0; i < 4; ++i) frames.push_back({angles[i], {{"volume_ratio", ratios[i]}}});
  return sweep("cylinder", method, animation, frames);
}

// By value: callers pass the temporary result of evaluate_checks.
CheckRecord find_check(const std::vector<CheckRecord>& checks, const std::string& method,
                       const std::string& check) {
  for (const CheckRecord& record : checks)
    if (record.method == method && record.check == check) return record;
  ADD_FAILURE() << "no check " << check << " for " << method;
  return {};
}

CheckSettings only_volume(double max) {
  CheckSettings settings;
  settings.distance_to_reference.max.reset();
  settings.volume.max = max;
  return settings;
}

TEST(LimitChecks, VolumeFailsAtTheWorstFrameAndSaysWhereAndByHowMuch) {
  Report report;
  report.runs = {volumes("lbs", {1.0, 0.99, 0.96, 0.94})};
  const auto checks = evaluate_checks(report, only_volume(0.05));
  const CheckRecord volume = find_check(checks, "lbs", "volume");
  EXPECT_EQ(volume.outcome, CheckOutcome::kFail);
  EXPECT_EQ(volume.kind, CheckKind::kAbsolute);
  ASSERT_TRUE(volume.margin.has_value());
  EXPECT_NEAR(*volume.margin, 0.05 - 0.06, 1e-12);
  EXPECT_NE(volume.message.find("0.0600 at bend @ 150 deg"), std::string::npos) << volume.message;
  EXPECT_EQ(volume.range, "every frame");
  EXPECT_EQ(find_check(checks, "lbs", "frames").outcome, CheckOutcome::kPass);
  EXPECT_EQ(find_check(checks, "lbs", "finite").outcome, CheckOutcome::kPass);
}

TEST(LimitChecks, ARangeLeavesOutTheFramesBeyondIt) {
  Report report;
  report.runs = {volumes("lbs", {1.0, 0.99, 0.96, 0.94})};
  CheckSettings settings = only_volume(0.05);
  settings.volume.range.through = 120.0;
  const CheckRecord volume = find_check(evaluate_checks(report, settings), "lbs", "volume");
  EXPECT_EQ(volume.outcome, CheckOutcome::kPass);
  EXPECT_NEAR(*volume.margin, 0.05 - 0.04, 1e-12);
  EXPECT_EQ(volume.range, "every animation through 120 deg");
  settings.volume.range.from = 130.0;
  settings.volume.range.through = 140.0;
  const CheckRecord empty = find_check(evaluate_checks(report, settings), "lbs", "volume");
  EXPECT_EQ(empty.outcome, CheckOutcome::kSkipped);
  EXPECT_NE(empty.message.find("no frame in the check's range"), std::string::npos);
}

TEST(LimitChecks, ARangeOfAnimationsLeavesOutTheOthers) {
  Report report;
  report.runs = {volumes("dqs", {1.0, 1.0, 1.0, 1.0}, "bend"),
                 volumes("dqs", {1.0, 0.9, 0.9, 0.9}, "twist")};
  CheckSettings settings = only_volume(0.05);
  EXPECT_EQ(find_check(evaluate_checks(report, settings), "dqs", "volume").outcome,
            CheckOutcome::kFail);
  settings.volume.range.animations = {"bend"};
  const CheckRecord bend = find_check(evaluate_checks(report, settings), "dqs", "volume");
  EXPECT_EQ(bend.outcome, CheckOutcome::kPass);
  EXPECT_EQ(bend.range, "bend");
}

TEST(LimitChecks, ExpectedFailureIsAmberAndAPassingOneIsUnexpected) {
  Report report;
  report.runs = {volumes("lbs", {1.0, 0.99, 0.96, 0.94}), volumes("ccm", {1.0, 1.0, 0.99, 0.99})};
  CheckSettings settings = only_volume(0.05);
  settings.expected = {{"volume", "lbs", "", "LBS collapses by design"},
                       {"volume", "ccm", "", "a stale expectation"}};
  const auto checks = evaluate_checks(report, settings);
  const CheckRecord lbs = find_check(checks, "lbs", "volume");
  EXPECT_EQ(lbs.outcome, CheckOutcome::kExpectedFailure);
  EXPECT_FALSE(lbs.unexpected());
  EXPECT_EQ(lbs.expected_reason, "LBS collapses by design");
  const CheckRecord ccm = find_check(checks, "ccm", "volume");
  EXPECT_EQ(ccm.outcome, CheckOutcome::kUnexpectedPass);
  EXPECT_TRUE(ccm.unexpected());
  const CheckTally tally = tally_checks(checks);
  EXPECT_EQ(tally.xfail, 1u);
  EXPECT_EQ(tally.xpass, 1u);
  EXPECT_EQ(tally.unexpected(), 1u);
  // An expectation for another scene does not apply.
  settings.expected = {{"volume", "lbs", "arm", "only the arm"}};
  EXPECT_EQ(find_check(evaluate_checks(report, settings), "lbs", "volume").outcome,
            CheckOutcome::kFail);
}

TEST(LimitChecks, VolumeLossIsComparedWithLbsOverTheSameFrames) {
  Report report;
  report.runs = {volumes("lbs", {1.0, 0.99, 0.96, 0.90}), volumes("psd", {1.0, 0.999, 0.99, 0.96}),
                 volumes("ccm", {1.0, 0.99, 0.97, 0.93})};
  CheckSettings settings = only_volume(1.0);
  settings.volume_loss_vs_lbs.max = 0.5;
  const auto checks = evaluate_checks(report, settings);
  const CheckRecord psd = find_check(checks, "psd", "volume_loss_vs_lbs");
  EXPECT_EQ(psd.kind, CheckKind::kRelative);
  EXPECT_EQ(psd.outcome, CheckOutcome::kPass);  // 0.04 / 0.10
  EXPECT_NEAR(*psd.margin, 0.5 - 0.4, 1e-12);
  const CheckRecord ccm = find_check(checks, "ccm", "volume_loss_vs_lbs");
  EXPECT_EQ(ccm.outcome, CheckOutcome::kFail);  // 0.07 / 0.10
  EXPECT_NE(ccm.message.find("0.700 of LBS's 0.1000"), std::string::npos) << ccm.message;
  for (const CheckRecord& check : checks)
    EXPECT_FALSE(check.method == "lbs" && check.check == "volume_loss_vs_lbs");
  // Through 120 degrees only: 0.03 / 0.04.
  settings.volume_loss_vs_lbs.range.through = 120.0;
  EXPECT_EQ(find_check(evaluate_checks(report, settings), "ccm", "volume_loss_vs_lbs").outcome,
            CheckOutcome::kFail);
  // Without LBS in the run there is nothing to compare with.
  report.runs.erase(report.runs.begin());
  EXPECT_EQ(find_check(evaluate_checks(report, settings), "ccm", "volume_loss_vs_lbs").outcome,
            CheckOutcome::kSkipped);
}

TEST(LimitChecks, SelfIntersectionsAreCountedBeyondTheReferencesOwn) {
  Report report;
  report.runs = {
      sweep("cylinder", "dqs", "bend",
            {{0.0, {{"self_intersections", 0}, {"reference_self_intersections", 0}}},
             {90.0, {{"self_intersections", 12}, {"reference_self_intersections", 10}}},
             {150.0, {{"self_intersections", 90}, {"reference_self_intersections", 4}}}})};
  CheckSettings settings = only_volume(1.0);
  settings.self_intersections_vs_reference.max = 2.0;
  settings.self_intersections_vs_reference.range.through = 120.0;
  const CheckRecord within =
      find_check(evaluate_checks(report, settings), "dqs", "self_intersections_vs_reference");
  EXPECT_EQ(within.outcome, CheckOutcome::kPass);
  EXPECT_NEAR(*within.margin, 0.0, 1e-12);
  settings.self_intersections_vs_reference.max = 1.0;
  EXPECT_EQ(find_check(evaluate_checks(report, settings), "dqs", "self_intersections_vs_reference")
                .outcome,
            CheckOutcome::kFail);
  settings.self_intersections_vs_reference.range.through = 150.0;
  settings.self_intersections_vs_reference.max = 85.0;
  const CheckRecord all =
      find_check(evaluate_checks(report, settings), "dqs", "self_intersections_vs_reference");
  EXPECT_EQ(all.outcome, CheckOutcome::kFail);
  EXPECT_NE(all.message.find("86 self-intersecting pairs beyond the reference's own at bend @ 150"),
            std::string::npos)
      << all.message;
}

TEST(LimitChecks, NullMetricsSkipWithTheirReason) {
  Report report;
  report.runs = {sweep("cylinder", "ccm", "bend", {{0.0, {}}, {90.0, {}}})};
  for (FrameRecord& frame : report.runs[0].frames) {
    frame.metrics["surface_distance_rms"] = std::nullopt;
    frame.null_reasons["surface_distance_rms"] = "reference: soft-weighted rig";
  }
  CheckSettings settings;
  const CheckRecord distance =
      find_check(evaluate_checks(report, settings), "ccm", "distance_to_reference");
  EXPECT_EQ(distance.outcome, CheckOutcome::kSkipped);
  EXPECT_NE(distance.message.find("soft-weighted rig"), std::string::npos);
}

// The distance check judges the shape distance: skin that slides along the limb (a large
// vertex-to-vertex distance on the same shape) passes, a shape that leaves the reference's
// fails, whatever its vertex-to-vertex figure.
TEST(LimitChecks, DistanceToReferenceJudgesTheShapeDistance) {
  CheckSettings settings;  // distance_to_reference: max 0.10
  Report sliding;
  sliding.runs = {sweep("cylinder", "ccm", "bend",
                        {{0.0, {{"surface_distance_rms", 0.0}, {"rms_to_reference", 0.0}}},
                         {90.0, {{"surface_distance_rms", 0.05}, {"rms_to_reference", 0.5}}}})};
  const CheckRecord pass =
      find_check(evaluate_checks(sliding, settings), "ccm", "distance_to_reference");
  EXPECT_EQ(pass.outcome, CheckOutcome::kPass) << pass.message;
  EXPECT_NE(pass.message.find("worst surface_distance_rms = 0.0500 limb radii at bend @ 90"),
            std::string::npos)
      << pass.message;
  Report off_shape;
  off_shape.runs = {sweep("cylinder", "ccm", "bend",
                          {{90.0, {{"surface_distance_rms", 0.2}, {"rms_to_reference", 0.05}}}})};
  EXPECT_EQ(
      find_check(evaluate_checks(off_shape, settings), "ccm", "distance_to_reference").outcome,
      CheckOutcome::kFail);
}

ClaimSpec volume_claim() {
  ClaimSpec claim;
  claim.id = "volume_kept";
  claim.statement = "PSD and CCM do not show LBS's volume loss";
  claim.kind = ClaimKind::kVolumeKept;
  claim.methods = {"psd", "ccm"};
  claim.against = "lbs";
  claim.range.through = 120.0;
  claim.max_loss = 0.01;
  return claim;
}

TEST(Claims, VolumeKeptHoldsWithinTheToleranceAndFailsBeyondIt) {
  Report report;
  report.runs = {volumes("lbs", {1.0, 0.99, 0.965, 0.95}), volumes("psd", {1.0, 0.999, 0.995, 0.9}),
                 volumes("ccm", {1.0, 0.998, 0.992, 0.9})};
  const auto claims = evaluate_claims(report, {volume_claim()});
  ASSERT_EQ(claims.size(), 1u);
  const CheckRecord claim = claims[0];
  EXPECT_EQ(claim.kind, CheckKind::kClaim);
  EXPECT_EQ(claim.outcome, CheckOutcome::kPass) << claim.message;
  EXPECT_EQ(claim.method, "psd, ccm");
  EXPECT_EQ(claim.statement, "PSD and CCM do not show LBS's volume loss");
  EXPECT_NEAR(*claim.margin, 0.01 - 0.008, 1e-12);
  EXPECT_NE(claim.message.find("ccm worst 0.80 % (at bend @ 120 deg)"), std::string::npos)
      << claim.message;
  EXPECT_NE(claim.message.find("lbs loses 3.50 %"), std::string::npos) << claim.message;
  // CCM at 1.2 %: the claim is red, by 0.2 %.
  report.runs[2] = volumes("ccm", {1.0, 0.998, 0.988, 0.9});
  const CheckRecord red = evaluate_claims(report, {volume_claim()})[0];
  EXPECT_EQ(red.outcome, CheckOutcome::kFail);
  EXPECT_NEAR(*red.margin, -0.002, 1e-12);
  // Losing no less than LBS is a failure even within the tolerance.
  report.runs[0] = volumes("lbs", {1.0, 0.999, 0.995, 0.95});
  report.runs[2] = volumes("ccm", {1.0, 0.999, 0.995, 0.9});
  report.runs[1] = volumes("psd", {1.0, 0.999, 0.996, 0.9});
  const CheckRecord tie = evaluate_claims(report, {volume_claim()})[0];
  EXPECT_EQ(tie.outcome, CheckOutcome::kFail);
  EXPECT_NE(tie.message.find("not less than lbs"), std::string::npos) << tie.message;
}

TEST(Claims, AClaimWhoseMethodDidNotRunIsNotEvaluatedNeverExpected) {
  Report report;
  report.runs = {volumes("lbs", {1.0, 0.99, 0.965, 0.95}), volumes("ccm", {1.0, 1.0, 1.0, 1.0})};
  const CheckRecord claim = evaluate_claims(report, {volume_claim()})[0];
  EXPECT_EQ(claim.outcome, CheckOutcome::kSkipped);
  EXPECT_NE(claim.message.find("psd is not in this run"), std::string::npos);
}

TEST(Claims, FewerSampleVertices) {
  ClaimSpec claim;
  claim.id = "four_vertex_sample";
  claim.kind = ClaimKind::kFewerSampleVertices;
  claim.methods = {"ccm"};
  claim.against = "psd";
  claim.max_vertices = 4;
  Report report;
  report.runs = {sweep("cylinder", "psd", "bend", {{0.0, {}}}, 12),
                 sweep("cylinder", "ccm", "bend", {{0.0, {}}}, 4)};
  CheckRecord record = evaluate_claims(report, {claim})[0];
  EXPECT_EQ(record.outcome, CheckOutcome::kPass);
  EXPECT_NE(record.message.find("ccm 4 (at most 4), psd 12"), std::string::npos) << record.message;
  report.runs[1].sample_vertices = 5;
  EXPECT_EQ(evaluate_claims(report, {claim})[0].outcome, CheckOutcome::kFail);
  report.runs[1].sample_vertices = 4;
  report.runs[0].sample_vertices = 4;  // PSD needs no more than CCM: the claim is void
  EXPECT_EQ(evaluate_claims(report, {claim})[0].outcome, CheckOutcome::kFail);
}

TEST(Claims, LessCollapseComparesTheSameFrames) {
  ClaimSpec claim;
  claim.id = "lbs_collapses";
  claim.kind = ClaimKind::kLessCollapse;
  claim.methods = {"ccm"};
  claim.against = "lbs";
  claim.range.from = 30.0;
  Report report;
  report.runs = {sweep("cylinder", "lbs", "bend",
                       {{0.0, {{"joint_min_distance_ratio", 1.0}}},
                        {30.0, {{"joint_min_distance_ratio", 0.95}}},
                        {90.0, {{"joint_min_distance_ratio", 0.70}}}}),
                 sweep("cylinder", "ccm", "bend",
                       {{0.0, {{"joint_min_distance_ratio", 1.0}}},
                        {30.0, {{"joint_min_distance_ratio", 0.96}}},
                        {90.0, {{"joint_min_distance_ratio", 0.90}}}})};
  CheckRecord record = evaluate_claims(report, {claim})[0];
  EXPECT_EQ(record.outcome, CheckOutcome::kPass) << record.message;
  EXPECT_NEAR(*record.margin, 0.01, 1e-12);
  EXPECT_NE(record.message.find("at bend @ 30 deg"), std::string::npos) << record.message;
  // Equal at the bind pose, outside the range; equal at 30 degrees fails.
  report.runs[1].frames[1].metrics["joint_min_distance_ratio"] = 0.95;
  EXPECT_EQ(evaluate_claims(report, {claim})[0].outcome, CheckOutcome::kFail);
}

TEST(Claims, CuspNeedsACreaseAndNoPairsBeyondTheReference) {
  ClaimSpec claim;
  claim.id = "cusp";
  claim.kind = ClaimKind::kCusp;
  claim.methods = {"ccm"};
  claim.range.from = 120.0;
  claim.min_dihedral_deg = 60.0;
  claim.max_extra_pairs = 0;
  auto frame = [](double dihedral, double pairs, double reference_pairs) {
    return Metrics{{"max_dihedral_deg", dihedral},
                   {"self_intersections", pairs},
                   {"reference_self_intersections", reference_pairs}};
  };
  Report report;
  report.runs = {sweep("cylinder", "ccm", "bend",
                       {{90.0, frame(20.0, 50.0, 0.0)},
                        {120.0, frame(70.0, 3.0, 3.0)},
                        {150.0, frame(95.0, 8.0, 9.0)}})};
  EXPECT_EQ(evaluate_claims(report, {claim})[0].outcome, CheckOutcome::kPass)
      << evaluate_claims(report, {claim})[0].message;
  report.runs[0].frames[1].metrics["max_dihedral_deg"] = 55.0;  // no crease at 120
  const CheckRecord flat = evaluate_claims(report, {claim})[0];
  EXPECT_EQ(flat.outcome, CheckOutcome::kFail);
  EXPECT_NE(flat.message.find("crease of at least 55.0 deg (at bend @ 120 deg"), std::string::npos)
      << flat.message;
  report.runs[0].frames[1].metrics["max_dihedral_deg"] = 70.0;
  report.runs[0].frames[2].metrics["self_intersections"] = 10.0;  // one pair through itself
  EXPECT_EQ(evaluate_claims(report, {claim})[0].outcome, CheckOutcome::kFail);
}

TEST(Claims, VolumeLikeNeedsTheOthersVolumeAndNoMorePairs) {
  ClaimSpec claim;
  claim.id = "cor_twist_like_dqs";
  claim.kind = ClaimKind::kVolumeLike;
  claim.methods = {"cor"};
  claim.against = "dqs";
  claim.max_loss = 0.005;
  auto frame = [](double volume, double pairs) {
    return Metrics{{"volume_ratio", volume}, {"self_intersections", pairs}};
  };
  Report report;
  report.runs = {sweep("arm", "dqs", "twist", {{0.0, frame(1.0, 0.0)}, {90.0, frame(0.998, 2.0)}}),
                 sweep("arm", "cor", "twist", {{0.0, frame(1.0, 0.0)}, {90.0, frame(0.995, 2.0)}})};
  const CheckRecord holds = evaluate_claims(report, {claim})[0];
  EXPECT_EQ(holds.outcome, CheckOutcome::kPass) << holds.message;
  EXPECT_NEAR(*holds.margin, 0.005 - 0.003, 1e-12);
  report.runs[1].frames[1].metrics["volume_ratio"] = 0.99;  // 0.8 % from DQS's
  EXPECT_EQ(evaluate_claims(report, {claim})[0].outcome, CheckOutcome::kFail);
  report.runs[1].frames[1].metrics["volume_ratio"] = 0.998;
  report.runs[1].frames[1].metrics["self_intersections"] = 3.0;  // one pair more
  const CheckRecord more = evaluate_claims(report, {claim})[0];
  EXPECT_EQ(more.outcome, CheckOutcome::kFail);
  EXPECT_NE(more.message.find("at most 1 self-intersecting pairs more than dqs"), std::string::npos)
      << more.message;
}

TEST(Claims, SmootherJointNeedsASmallerFoldAtEveryFrame) {
  ClaimSpec claim;
  claim.id = "ddm_smoother_joint";
  claim.kind = ClaimKind::kSmootherJoint;
  claim.methods = {"ddm"};
  claim.against = "lbs";
  auto fold = [](double deg) { return Metrics{{"max_dihedral_deg", deg}}; };
  Report report;
  report.runs = {sweep("cylinder", "lbs", "bend", {{60.0, fold(40.0)}, {120.0, fold(80.0)}}),
                 sweep("cylinder", "ddm", "bend", {{60.0, fold(30.0)}, {120.0, fold(75.0)}})};
  const CheckRecord holds = evaluate_claims(report, {claim})[0];
  EXPECT_EQ(holds.outcome, CheckOutcome::kPass) << holds.message;
  EXPECT_NEAR(*holds.margin, 5.0, 1e-12);
  report.runs[1].frames[1].metrics["max_dihedral_deg"] = 81.0;
  const CheckRecord red = evaluate_claims(report, {claim})[0];
  EXPECT_EQ(red.outcome, CheckOutcome::kFail);
  EXPECT_NE(red.message.find("by at least -1.00 deg (at bend @ 120 deg"), std::string::npos)
      << red.message;
}

TEST(Claims, AClaimOfAnAnimationASceneLacksIsNotAboutThatScene) {
  ClaimSpec claim = volume_claim();
  claim.range.animations = {"twist"};
  Report report;
  report.runs = {volumes("lbs", {1.0, 0.99, 0.965, 0.95}), volumes("psd", {1.0, 1.0, 1.0, 1.0}),
                 volumes("ccm", {1.0, 1.0, 1.0, 1.0})};
  EXPECT_TRUE(evaluate_claims(report, {claim}).empty());
}

TEST(VerdictComparison, AClaimThatStopsHoldingIsARegressionEvenWithinTheTolerances) {
  Report baseline, current;
  baseline.runs = {volumes("lbs", {1.0, 0.99, 0.965, 0.95}), volumes("psd", {1.0, 1.0, 0.995, 0.9}),
                   volumes("ccm", {1.0, 1.0, 0.991, 0.9})};
  current.runs = baseline.runs;
  current.runs[2] = volumes("ccm", {1.0, 1.0, 0.989, 0.9});  // 0.2 % worse: within tolerances
  baseline.checks = evaluate_claims(baseline, {volume_claim()});
  current.checks = evaluate_claims(current, {volume_claim()});
  const auto changes = compare_verdicts(baseline, current);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].item, "cylinder claim volume_kept");
  EXPECT_EQ(changes[0].baseline, CheckOutcome::kPass);
  EXPECT_EQ(changes[0].current, CheckOutcome::kFail);
  EXPECT_TRUE(changes[0].regression());
  // The way back is a change, not a regression; an unchanged verdict is not listed.
  EXPECT_FALSE(compare_verdicts(current, baseline)[0].regression());
  EXPECT_TRUE(compare_verdicts(current, current).empty());
  // A check the baseline did not have is new, never a regression.
  Report empty_baseline;
  const auto fresh = compare_verdicts(empty_baseline, current);
  ASSERT_EQ(fresh.size(), 1u);
  EXPECT_FALSE(fresh[0].baseline.has_value());
  EXPECT_FALSE(fresh[0].regression());
  // An expected failure that starts passing is a regression of the expectation.
  VerdictChange stale{"cylinder/lbs volume", CheckOutcome::kExpectedFailure,
                      CheckOutcome::kUnexpectedPass, ""};
  EXPECT_TRUE(stale.regression());
}

TEST(VerdictScenario, DefaultScenarioHasTheClaimsAndRelativeChecks) {
  const Scenario scenario = default_scenario();
  std::set<std::string> ids;
  for (const ClaimSpec& claim : scenario.claims) ids.insert(claim.id);
  EXPECT_EQ(
      ids, (std::set<std::string>{"volume_kept", "four_vertex_sample", "lbs_collapses",
                                  "lbs_collapses_arm", "cusp", "ccm_twist_volume",
                                  "dqs_twist_volume", "cor_twist_like_dqs", "ddm_smoother_joint"}));
  EXPECT_TRUE(scenario.checks.volume_loss_vs_lbs.max.has_value());
  EXPECT_TRUE(scenario.checks.self_intersections_vs_reference.max.has_value());
  EXPECT_FALSE(scenario.checks.self_intersection_frames.max.has_value());
  for (const ExpectedFailure& expected : scenario.checks.expected)
    EXPECT_FALSE(expected.reason.empty()) << expected.check << " " << expected.method;
}

TEST(VerdictScenario, KeysAreReadAndBadOnesNamed) {
  const std::string scene = "[[scene]]\nkind = \"cylinder\"\n";
  const Scenario parsed = parse_scenario(
      scene +
          "[checks.volume]\nmax = 0.02\nfrom = 30\nthrough = 90\nanimations = [\"bend\"]\n"
          "[checks.distance_to_reference]\nenabled = false\n"
          "[[checks.expected]]\ncheck = \"volume\"\nmethod = \"lbs\"\nreason = \"why\"\n"
          "[[claim]]\nid = \"c\"\nstatement = \"s\"\nkind = \"cusp\"\nmethods = [\"ccm\"]\n"
          "min_dihedral_deg = 45\nmax_extra_pairs = 3\n",
      "inline");
  EXPECT_DOUBLE_EQ(*parsed.checks.volume.max, 0.02);
  EXPECT_DOUBLE_EQ(parsed.checks.volume.range.from, 30.0);
  EXPECT_DOUBLE_EQ(parsed.checks.volume.range.through, 90.0);
  EXPECT_EQ(parsed.checks.volume.range.animations, std::vector<std::string>{"bend"});
  EXPECT_FALSE(parsed.checks.distance_to_reference.max.has_value());
  ASSERT_EQ(parsed.checks.expected.size(), 1u);
  EXPECT_EQ(parsed.checks.expected[0].reason, "why");
  ASSERT_EQ(parsed.claims.size(), 1u);
  EXPECT_EQ(parsed.claims[0].kind, ClaimKind::kCusp);
  EXPECT_DOUBLE_EQ(parsed.claims[0].min_dihedral_deg, 45.0);
  EXPECT_EQ(parsed.claims[0].max_extra_pairs, 3);

  auto error_of = [&](const std::string& text) {
    try {
      parse_scenario(scene + text, "inline");
    } catch (const ScenarioError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("[checks]\nmax_volume_loss = 0.05\n").find("replaced by [checks.volume]"),
            std::string::npos);
  EXPECT_NE(error_of("[[checks.expected]]\ncheck = \"cusp\"\nmethod = \"ccm\"\nreason = \"r\"\n")
                .find("claims and the frames and finite checks are never expected to fail"),
            std::string::npos);
  EXPECT_NE(error_of("[[checks.expected]]\ncheck = \"volume\"\nmethod = \"lbs\"\n")
                .find("missing key 'reason'"),
            std::string::npos);
  EXPECT_NE(error_of("[checks.volume]\nthrough = 10\nfrom = 20\n").find("must be >= from"),
            std::string::npos);
  EXPECT_NE(error_of("[[claim]]\nid = \"a\"\nstatement = \"s\"\nkind = \"vibes\"\nmethods = "
                     "[\"ccm\"]\n")
                .find("'vibes' is not a claim kind"),
            std::string::npos);
  EXPECT_NE(error_of("[[claim]]\nid = \"a\"\nstatement = \"s\"\nkind = \"cusp\"\nmethods = "
                     "[\"ccm\"]\nmax_loss = 0.1\n")
                .find("'claim[0].max_loss': unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("[[claim]]\nid = \"a\"\nstatement = \"s\"\nkind = \"less_collapse\"\n"
                     "methods = [\"ccm\"]\n")
                .find("needs the method it is compared with"),
            std::string::npos);
  EXPECT_NE(error_of("[[claim]]\nid = \"a\"\nstatement = \"s\"\nkind = \"cusp\"\nmethods = "
                     "[\"ccm\"]\n[[claim]]\nid = \"a\"\nstatement = \"t\"\nkind = \"cusp\"\n"
                     "methods = [\"ccm\"]\n")
                .find("used by an earlier claim"),
            std::string::npos);
}

}  // namespace
}  // namespace ccm::reports
