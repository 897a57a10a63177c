// The verdicts bite: a scenario that degrades CCM on purpose (its joint back to knot rings
// through the blend zone, its chains in world space: the "LBS with a bulge" it used to be)
// turns the volume claim red, makes `run --fail-on-checks` exit 8, and `compare` against the
// healthy run reports the regression; the healthy run passes the same gate.
#include <gtest/gtest.h>

#include <ccm/reports/report_json.hpp>
#include <nlohmann/json.hpp>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

namespace fs = std::filesystem;
using testing::ccm_suite;
using testing::fresh_folder;
using testing::read_text;
using testing::write_text;

// A small cylinder, LBS and CCM only, no pictures: seconds, not minutes.
std::string gate_scenario(const std::string& ccm_keys) {
  return R"(name = "gate"
methods = ["lbs", "ccm"]

[[scene]]
name = "cylinder"
kind = "cylinder"
rings = 32
segments = 16
animations = ["bend"]
bend = { first_deg = 0.0, last_deg = 120.0, step_deg = 30.0 }

[[claim]]
id = "volume_kept"
statement = "CCM does not show LBS's volume loss"
kind = "volume_kept"
methods = ["ccm"]
against = "lbs"
through = 120.0
max_loss = 0.02

[checks.distance_to_reference]
enabled = false

# CCM's sample from the DQS pose: this test is about the gate, not about the reference (from
# the Neo-Hookean reference, whose soft elbow thins, CCM loses 3 % at 120 degrees here).
[samples]
source = "dqs"

[[checks.expected]]
check = "volume"
method = "lbs"
reason = "LBS loses volume at a bending joint by construction"

[checks.volume]
max = 0.02

[ccm]
)" + ccm_keys;
}

const CheckRecord* find(const Report& report, const std::string& check) {
  for (const CheckRecord& record : report.checks)
    if (record.check == check && (record.kind == CheckKind::kClaim || record.method == "ccm"))
      return &record;
  return nullptr;
}

TEST(VerdictGate, DegradedCcmTurnsTheClaimRedTheGateNonZeroAndCompareReportsIt) {
  const fs::path folder = fresh_folder();
  write_text(folder / "healthy.toml", gate_scenario(""));
  write_text(folder / "degraded.toml",
             gate_scenario("knot_rule = \"blend_rings\"\nspline_frame = \"world\"\n"));

  const auto healthy =
      ccm_suite({"run", "--scenario", (folder / "healthy.toml").string(), "--out",
                 (folder / "healthy").string(), "--no-images", "--fail-on-checks"});
  ASSERT_EQ(healthy.exit_code, kExitSuccess) << healthy.err << healthy.out;
  const Report good = read_report_folder((folder / "healthy").string());
  ASSERT_NE(find(good, "volume_kept"), nullptr);
  EXPECT_EQ(find(good, "volume_kept")->outcome, CheckOutcome::kPass)
      << find(good, "volume_kept")->message;

  const auto degraded =
      ccm_suite({"run", "--scenario", (folder / "degraded.toml").string(), "--out",
                 (folder / "degraded").string(), "--no-images", "--fail-on-checks"});
  EXPECT_EQ(degraded.exit_code, kExitChecksFailed) << degraded.err << degraded.out;
  EXPECT_NE(degraded.err.find("FAILED claim cylinder/ccm (volume_kept)"), std::string::npos)
      << degraded.err;
  const Report bad = read_report_folder((folder / "degraded").string());
  ASSERT_NE(find(bad, "volume_kept"), nullptr);
  EXPECT_EQ(find(bad, "volume_kept")->outcome, CheckOutcome::kFail);
  ASSERT_TRUE(find(bad, "volume_kept")->margin.has_value());
  EXPECT_LT(*find(bad, "volume_kept")->margin, 0.0);
  const std::string junit = read_text(folder / "degraded/junit.xml");
  EXPECT_NE(junit.find("name=\"volume_kept\"><failure"), std::string::npos) << junit;
  EXPECT_NE(junit.find("type=\"claim\""), std::string::npos);
  // LBS's expected failure stays amber in both runs: junit skips it with the reason.
  EXPECT_NE(junit.find("expected failure: LBS loses volume"), std::string::npos);

  // Without the gate the same degraded run completes with exit 0, as documented.
  const auto ungated =
      ccm_suite({"--quiet", "run", "--scenario", (folder / "degraded.toml").string(), "--out",
                 (folder / "ungated").string(), "--no-images"});
  EXPECT_EQ(ungated.exit_code, kExitSuccess) << ungated.err;

  const auto compared =
      ccm_suite({"compare", (folder / "healthy").string(), (folder / "degraded").string()});
  EXPECT_EQ(compared.exit_code, kExitRegression) << compared.out;
  EXPECT_NE(compared.out.find("REGRESSION verdict cylinder claim volume_kept: pass -> fail"),
            std::string::npos)
      << compared.out;
  EXPECT_NE(compared.out.find("REGRESSION cylinder/ccm/bend"), std::string::npos) << compared.out;
  const nlohmann::json result = nlohmann::json::parse(read_text(folder / "degraded/compare.json"));
  bool listed = false;
  for (const auto& verdict : result["verdicts"])
    listed = listed || (verdict["item"] == "cylinder claim volume_kept" &&
                        verdict["verdict"] == "regression");
  EXPECT_TRUE(listed) << result["verdicts"].dump();
}

}  // namespace
}  // namespace ccm::reports
