// `ccm-suite compare` and `baseline update`: exit codes 0 / 1 / 2, direction-aware metric
// tolerances, image comparison, and coverage changes reported as such.
#include <gtest/gtest.h>

#include <ccm/reports/report_comparison.hpp>
#include <nlohmann/json.hpp>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::ccm_suite;
using testing::fresh_folder;
using testing::read_text;
using testing::write_text;
namespace fs = std::filesystem;

// The smoke scenario, reduced to the cylinder and with `ccm_line` as its [ccm] table.
fs::path cylinder_scenario(const fs::path& folder, const std::string& name,
                           const std::string& ccm_line) {
  std::string text = read_text(testing::smoke_scenario());
  text = text.substr(0, text.find("[[scene]]\nname = \"arm\""));
  text += "[ccm]\n" + ccm_line + "\n[images]\nwidth = 48\nheight = 48\n";
  const fs::path path = folder / name;
  write_text(path, text);
  return path;
}

// Tension and tangent rule shape the world-space splines; in the bones' frame (the default)
// every chain passes through knots at their rest positions, which any tension interpolates
// the same way, so there they change nothing.
const std::string kWorld = "spline_frame = \"world\"";

fs::path run_report(const fs::path& scenario, const fs::path& out) {
  const auto result =
      ccm_suite({"--quiet", "run", "--scenario", scenario.string(), "--out", out.string()});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return out;
}

TEST(Compare, ReportWithItselfExits0AndBaselineUpdateKeepsIt) {
  const fs::path folder = fresh_folder();
  const fs::path report =
      run_report(cylinder_scenario(folder, "a.toml", "tension = -0.5"), folder / "a");
  const auto same = ccm_suite({"compare", report.string(), report.string()});
  EXPECT_EQ(same.exit_code, 0) << same.out << same.err;
  EXPECT_NE(same.out.find("no regression"), std::string::npos) << same.out;
  const nlohmann::json json = nlohmann::json::parse(read_text(report / "compare.json"));
  EXPECT_EQ(json["regressed"], false);
  EXPECT_GT(json["metrics_compared"].get<int>(), 0);
  EXPECT_GT(json["images_compared"].get<int>(), 0);
  EXPECT_NE(read_text(report / "index.html").find("Comparison with the baseline"),
            std::string::npos);

  const fs::path baseline = folder / "baseline";
  EXPECT_EQ(ccm_suite({"baseline", "update", report.string(), baseline.string()}).exit_code, 0);
  EXPECT_TRUE(fs::exists(baseline / "report.json"));
  EXPECT_FALSE(fs::exists(baseline / "compare.json"));
  EXPECT_EQ(ccm_suite({"compare", baseline.string(), report.string()}).exit_code, 0);
}

TEST(Compare, CcmTensionChangeExits1NamingMetricsAndImages) {
  const fs::path folder = fresh_folder();
  const fs::path baseline = run_report(
      cylinder_scenario(folder, "a.toml", "tension = -0.5\n" + kWorld), folder / "baseline");
  const fs::path current = run_report(
      cylinder_scenario(folder, "b.toml", "tension = 0.5\n" + kWorld), folder / "current");
  const auto result = ccm_suite({"compare", baseline.string(), current.string()});
  EXPECT_EQ(result.exit_code, 1) << result.out << result.err;
  EXPECT_NE(result.out.find("REGRESSION cylinder/ccm/bend"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("rms_to_reference"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("REGRESSION image cylinder/ccm/bend"), std::string::npos) << result.out;
  // Only CCM changed: LBS, DQS and PSD are named nowhere.
  for (const char* other : {"cylinder/lbs/", "cylinder/dqs/", "cylinder/psd/"})
    EXPECT_EQ(result.out.find(other), std::string::npos) << other << "\n" << result.out;

  const nlohmann::json json = nlohmann::json::parse(read_text(current / "compare.json"));
  EXPECT_EQ(json["regressed"], true);
  bool diff_found = false;
  for (const auto& image : json["images"]) {
    EXPECT_EQ(image["run"], "cylinder/ccm/bend");
    if (!image["diff"].get<std::string>().empty())
      diff_found = diff_found || fs::exists(current / image["diff"].get<std::string>());
  }
  EXPECT_TRUE(diff_found);
  const std::string html = read_text(current / "index.html");
  EXPECT_NE(html.find("REGRESSIONS"), std::string::npos);
  EXPECT_NE(html.find("compare/diff/"), std::string::npos);
  // The baseline's images are copied into the report, so the page survives moving the baseline.
  EXPECT_EQ(html.find("file://"), std::string::npos);
  const std::size_t copy = html.find("compare/baseline/");
  ASSERT_NE(copy, std::string::npos);
  const std::string copied = html.substr(copy, html.find('"', copy) - copy);
  EXPECT_TRUE(fs::exists(current / copied)) << copied;
}

// The scenario's tangent_rule reaches the CCM deformer: eq. 1 as printed gives other CCM
// frames than the default non-uniform rule, and nothing else changes.
TEST(Compare, CcmTangentRuleChangesOnlyCcm) {
  const fs::path folder = fresh_folder();
  const fs::path baseline =
      run_report(cylinder_scenario(folder, "a.toml", "tangent_rule = \"non_uniform\"\n" + kWorld),
                 folder / "baseline");
  const fs::path current =
      run_report(cylinder_scenario(folder, "b.toml", "tangent_rule = \"paper\"\n" + kWorld),
                 folder / "current");
  const auto result = ccm_suite({"compare", baseline.string(), current.string()});
  EXPECT_EQ(result.exit_code, 1) << result.out << result.err;
  EXPECT_NE(result.out.find("cylinder/ccm/bend"), std::string::npos) << result.out;
  for (const char* other : {"cylinder/lbs/", "cylinder/dqs/", "cylinder/psd/"})
    EXPECT_EQ(result.out.find(other), std::string::npos) << other << "\n" << result.out;
}

// The scenario's sample_blend reaches the CCM deformer: PSD's RBF gives other CCM frames than
// the default collapse blend, and nothing else changes.
TEST(Compare, CcmSampleBlendChangesOnlyCcm) {
  const fs::path folder = fresh_folder();
  const fs::path baseline = run_report(
      cylinder_scenario(folder, "a.toml", "sample_blend = \"collapse\""), folder / "baseline");
  const fs::path current =
      run_report(cylinder_scenario(folder, "b.toml", "sample_blend = \"rbf\""), folder / "current");
  const auto result = ccm_suite({"compare", baseline.string(), current.string()});
  EXPECT_EQ(result.exit_code, 1) << result.out << result.err;
  EXPECT_NE(result.out.find("cylinder/ccm/bend"), std::string::npos) << result.out;
  for (const char* other : {"cylinder/lbs/", "cylinder/dqs/", "cylinder/psd/"})
    EXPECT_EQ(result.out.find(other), std::string::npos) << other << "\n" << result.out;
}

// The scenario's layout keys reach the CCM deformer's layout (rebuilt for the generated
// scene): knot rings through the blend zone give other CCM frames, and nothing else changes.
TEST(Compare, CcmKnotRuleChangesOnlyCcm) {
  const fs::path folder = fresh_folder();
  // The smoke cylinder's blend zone holds only the two rings that straddle the joint, which
  // both rules leave free: widen it so that the blend-ring rule puts knots in it.
  const auto wide = [&](const std::string& name, const std::string& ccm_line) {
    const fs::path path = cylinder_scenario(folder, name, ccm_line);
    std::string text = read_text(path);
    const std::string kind = "kind = \"cylinder\"\n";
    text.insert(text.find(kind) + kind.size(), "blend_half_width = 0.9\n");
    write_text(path, text);
    return path;
  };
  const fs::path baseline =
      run_report(wide("a.toml", "knot_rule = \"rigid\"\nlbs_ring_stride = 1"), folder / "baseline");
  const fs::path current = run_report(
      wide("b.toml", "knot_rule = \"blend_rings\"\nlbs_ring_stride = 1"), folder / "current");
  const auto result = ccm_suite({"compare", baseline.string(), current.string()});
  EXPECT_EQ(result.exit_code, 1) << result.out << result.err;
  EXPECT_NE(result.out.find("cylinder/ccm/bend"), std::string::npos) << result.out;
  for (const char* other : {"cylinder/lbs/", "cylinder/dqs/", "cylinder/psd/"})
    EXPECT_EQ(result.out.find(other), std::string::npos) << other << "\n" << result.out;
}

// The scenario's [samples] source reaches PSD and CCM (the sculpts they learn from) and
// nothing else: the ARAP reference as sample gives other PSD and CCM frames than DQS.
TEST(Compare, SampleSourceChangesOnlyPsdAndCcm) {
  const fs::path folder = fresh_folder();
  const fs::path baseline = run_report(
      cylinder_scenario(folder, "a.toml", "[samples]\nsource = \"dqs\""), folder / "baseline");
  const fs::path current = run_report(
      cylinder_scenario(folder, "b.toml", "[samples]\nsource = \"reference\""), folder / "current");
  const auto result = ccm_suite({"compare", baseline.string(), current.string()});
  EXPECT_EQ(result.exit_code, 1) << result.out << result.err;
  for (const char* changed : {"cylinder/ccm/bend", "cylinder/psd/bend"})
    EXPECT_NE(result.out.find(changed), std::string::npos) << changed << "\n" << result.out;
  for (const char* other : {"cylinder/lbs/", "cylinder/dqs/"})
    EXPECT_EQ(result.out.find(other), std::string::npos) << other << "\n" << result.out;
}

TEST(Compare, TruncatedOrMissingReportExitsBadReport) {
  const fs::path folder = fresh_folder();
  const fs::path report = folder / "a";
  ASSERT_EQ(ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(), "--out",
                       report.string(), "--scenes", "cylinder", "--methods", "lbs", "--no-images"})
                .exit_code,
            0);
  fs::copy(report, folder / "b", fs::copy_options::recursive);
  const std::string text = read_text(folder / "b/report.json");
  write_text(folder / "b/report.json", text.substr(0, text.size() / 2));
  const auto truncated = ccm_suite({"compare", report.string(), (folder / "b").string()});
  EXPECT_EQ(truncated.exit_code, kExitBadReport);
  EXPECT_NE(truncated.err.find("b/report.json"), std::string::npos) << truncated.err;
  EXPECT_NE(truncated.err.find("truncated"), std::string::npos) << truncated.err;

  const auto missing = ccm_suite({"compare", report.string(), (folder / "nowhere").string()});
  EXPECT_EQ(missing.exit_code, kExitBadReport);
  EXPECT_NE(missing.err.find("nowhere"), std::string::npos) << missing.err;

  nlohmann::json wrong = nlohmann::json::parse(text);
  wrong["schema_version"] = 99;
  write_text(folder / "b/report.json", wrong.dump());
  const auto schema = ccm_suite({"compare", report.string(), (folder / "b").string()});
  EXPECT_EQ(schema.exit_code, kExitBadReport);
  EXPECT_NE(schema.err.find("schema_version"), std::string::npos) << schema.err;
}

TEST(Compare, MissingAndNewRunsAreReported) {
  const fs::path folder = fresh_folder();
  const std::string smoke = testing::smoke_scenario().string();
  ASSERT_EQ(ccm_suite({"--quiet", "run", "--scenario", smoke, "--out", (folder / "both").string(),
                       "--scenes", "cylinder", "--methods", "lbs,dqs", "--no-images"})
                .exit_code,
            0);
  ASSERT_EQ(ccm_suite({"--quiet", "run", "--scenario", smoke, "--out", (folder / "one").string(),
                       "--scenes", "cylinder", "--methods", "lbs", "--no-images"})
                .exit_code,
            0);
  const auto lost = ccm_suite({"compare", (folder / "both").string(), (folder / "one").string()});
  EXPECT_EQ(lost.exit_code, 1);
  EXPECT_NE(lost.out.find("MISSING run: cylinder/dqs/bend"), std::string::npos) << lost.out;
  const auto gained = ccm_suite({"compare", (folder / "one").string(), (folder / "both").string()});
  EXPECT_EQ(gained.exit_code, 0);
  EXPECT_NE(gained.out.find("new run: cylinder/dqs/bend"), std::string::npos) << gained.out;
}

// Direction-aware tolerances on hand-made reports.
Report one_frame_report(double volume_ratio, double self_intersections) {
  Report report;
  RunRecord run;
  run.scene = "cylinder";
  run.method = "lbs";
  run.animation = "bend";
  FrameRecord frame;
  frame.metrics["volume_ratio"] = volume_ratio;
  frame.metrics["self_intersections"] = self_intersections;
  run.frames.push_back(frame);
  report.runs.push_back(run);
  return report;
}

TEST(Compare, ToleranceDirections) {
  Tolerances tolerances;
  tolerances.metrics["volume_ratio"] = {0.01, 0.0, Better::kCloserToOne};
  tolerances.metrics["self_intersections"] = {0.0, 0.0, Better::kLower};
  auto verdicts = [&](double v0, double s0, double v1, double s1) {
    const ComparisonResult result =
        compare_reports(one_frame_report(v0, s0), "a", one_frame_report(v1, s1), "b", tolerances);
    std::map<std::string, Verdict> out;
    for (const MetricChange& change : result.metric_changes) out[change.metric] = change.verdict;
    return out;
  };
  // Closer to 1 and fewer intersections: improvements, not regressions.
  auto better = verdicts(0.90, 5, 0.98, 2);
  EXPECT_EQ(better.at("volume_ratio"), Verdict::kImprovement);
  EXPECT_EQ(better.at("self_intersections"), Verdict::kImprovement);
  // Overshooting 1 by as much as it fell short before is no change of quality.
  EXPECT_TRUE(verdicts(0.95, 0, 1.05, 0).empty());
  // Within tolerance: nothing reported.
  EXPECT_TRUE(verdicts(0.95, 0, 0.945, 0).empty());
  auto worse = verdicts(0.95, 0, 0.93, 1);
  EXPECT_EQ(worse.at("volume_ratio"), Verdict::kRegression);
  EXPECT_EQ(worse.at("self_intersections"), Verdict::kRegression);
  // Per-joint metrics borrow the all-joint tolerance; timings are never compared.
  tolerances.metrics["joint_min_distance_ratio"] = {0.1, 0.0, Better::kHigher};
  EXPECT_EQ(tolerance_for(tolerances, "elbow_min_distance_ratio").better, Better::kHigher);
  EXPECT_TRUE(is_timing_metric("frame_ms"));
}

}  // namespace
}  // namespace ccm::reports
