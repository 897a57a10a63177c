// `run --shard K/N` and `merge`: the deal is deterministic and balanced, two shards merged
// are the single run (metric for metric, image for image, timings aside), and a merge that
// lacks a shard is marked incomplete and refused by compare. Parts that do not belong
// together, and bad --shard values, are errors that name them.
#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/matrix_run.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm/reports/shard_plan.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::ccm_suite;
using testing::fresh_folder;
using testing::read_text;
namespace fs = std::filesystem;
using nlohmann::json;

TEST(ShardPlan, ParsesKOverNAndRejectsTheRest) {
  const ShardSpec spec = parse_shard_spec("2/3");
  EXPECT_EQ(spec.index, 2);
  EXPECT_EQ(spec.count, 3);
  for (const char* bad : {"0/2", "3/2", "1/0", "2", "a/b", "1/2/3", "-1/2", "1/ 2", ""})
    EXPECT_THROW(parse_shard_spec(bad), UsageError) << bad;
}

TEST(ShardPlan, LongestProcessingTimeKeepsTheHugeUnitAlone) {
  std::vector<WorkUnit> units;
  for (int i = 0; i < 10; ++i)
    units.push_back({"small" + std::to_string(i), "lbs", "bend", 100, 10});
  units.push_back({"huge", "lbs", "bend", 10000, 10});
  assign_shards(units, 2);
  EXPECT_EQ(units.back().shard, 1);  // the largest goes first, to the lowest shard
  for (int i = 0; i < 10; ++i) EXPECT_EQ(units[i].shard, 2) << i;
  const std::vector<double> costs = shard_costs(units, 2);
  EXPECT_DOUBLE_EQ(costs[0], 100000.0);
  EXPECT_DOUBLE_EQ(costs[1], 10000.0);

  // Equal costs: dealt in the given order, round robin from shard 1; the same every time.
  std::vector<WorkUnit> equal(5, WorkUnit{"s", "m", "a", 10, 10});
  assign_shards(equal, 3);
  std::vector<int> shards;
  for (const WorkUnit& unit : equal) shards.push_back(unit.shard);
  EXPECT_EQ(shards, (std::vector<int>{1, 2, 3, 1, 2}));
  EXPECT_THROW(assign_shards(equal, 0), LogicError);
}

// A shard run without a manifest to fill is a bug of the caller (the command line always
// passes one), refused before any scene is run.
TEST(ShardPlan, AShardRunWithoutAManifestIsALogicError) {
  const Scenario scenario = parse_scenario(R"(methods = ["lbs"]
[[scene]]
name = "cylinder"
kind = "cylinder"
rings = 16
segments = 12
animations = ["bend"]
bend = { first_deg = 0.0, last_deg = 60.0, step_deg = 60.0 }
)",
                                           "shard.toml");
  RunOptions options;
  options.render = false;
  options.shard = ShardSpec{1, 2};
  std::ostringstream out;
  Progress progress(out, ProgressStyle::kQuiet);
  EXPECT_THROW(run_matrix(scenario, options, progress), LogicError);
  EXPECT_EQ(out.str(), "");
}

// report.json without what may differ between two runs of the same scenario.
json comparable(const fs::path& folder) {
  json root = json::parse(read_text(folder / "report.json"));
  for (const char* key : {"timing_s", "created_utc", "reference_cache", "machine"}) root.erase(key);
  for (json& run : root["runs"])
    for (json& frame : run["frames"]) frame.erase("frame_ms");
  return root;
}

std::set<std::string> files_below(const fs::path& folder) {
  std::set<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (entry.is_regular_file()) files.insert(fs::relative(entry.path(), folder).string());
  return files;
}

struct ShardedRuns {
  fs::path folder, single, shard1, shard2;
};

// `extra`: options of all three runs (the error-path tests run a cheaper matrix).
ShardedRuns run_single_and_two_shards(const std::vector<std::string>& extra = {}) {
  ShardedRuns runs;
  runs.folder = fresh_folder();
  const std::string scenario = testing::smoke_scenario().string();
  runs.single = runs.folder / "single";
  runs.shard1 = runs.folder / "part1";
  runs.shard2 = runs.folder / "part2";
  for (const auto& [out, shard] :
       {std::pair{runs.single, std::string()}, std::pair{runs.shard1, std::string("1/2")},
        std::pair{runs.shard2, std::string("2/2")}}) {
    std::vector<std::string> args{"--quiet", "run", "--scenario", scenario, "--out", out.string()};
    if (!shard.empty()) args.insert(args.end(), {"--shard", shard});
    args.insert(args.end(), extra.begin(), extra.end());
    const auto result = ccm_suite(args);
    EXPECT_EQ(result.exit_code, 0) << result.err;
  }
  return runs;
}

TEST(ShardMerge, TwoShardsMergedAreTheSingleRun) {
  const ShardedRuns runs = run_single_and_two_shards();
  // Each shard is a partial report, marked, with part of the units and no verdicts.
  const json part1 = json::parse(read_text(runs.shard1 / "report.json"));
  const json part2 = json::parse(read_text(runs.shard2 / "report.json"));
  EXPECT_EQ(part1["shard"]["index"], 1);
  EXPECT_EQ(part2["shard"]["count"], 2);
  EXPECT_EQ(part1["shard"]["scenario_hash"], part2["shard"]["scenario_hash"]);
  const json single_json = json::parse(read_text(runs.single / "report.json"));
  EXPECT_GT(part1["runs"].size(), 0u);
  EXPECT_GT(part2["runs"].size(), 0u);
  EXPECT_EQ(part1["runs"].size() + part2["runs"].size(), single_json["runs"].size());
  EXPECT_TRUE(part1["checks"].empty());
  // A shard is not a report to compare.
  const auto refused = ccm_suite({"compare", runs.single.string(), runs.shard1.string()});
  EXPECT_EQ(refused.exit_code, kExitBadReport);
  EXPECT_NE(refused.err.find("shard 1 of 2"), std::string::npos) << refused.err;

  const fs::path merged = runs.folder / "merged";
  const auto merge =
      ccm_suite({"merge", runs.shard2.string(), runs.shard1.string(), "--out", merged.string()});
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  const json a = comparable(runs.single);
  const json b = comparable(merged);
  for (auto it = a.begin(); it != a.end(); ++it)
    EXPECT_EQ(*it, b.value(it.key(), json())) << "report.json key " << it.key() << " differs";
  EXPECT_EQ(a, b);
  // The verdicts were made over the merged runs: the claims compare methods of both shards.
  EXPECT_FALSE(b["checks"].empty());

  // Image for image (per-frame pictures, contact sheets with the reference row, the paper's
  // figures, close-ups, heat maps), plot for plot and the 3D viewer's data, byte for byte;
  // only the plot of the deformer's time per frame may differ.
  const std::set<std::string> single_files = files_below(runs.single);
  EXPECT_EQ(single_files, files_below(merged));
  std::size_t images = 0;
  for (const std::string& file : single_files) {
    const fs::path path(file);
    if (path.extension() != ".png" && path.extension() != ".svg" && path.extension() != ".js")
      continue;
    if (path.stem().string().ends_with("frame_ms")) continue;
    ++images;
    EXPECT_EQ(read_text(runs.single / file), read_text(merged / file)) << file << " differs";
  }
  EXPECT_GT(images, 40u);
  EXPECT_TRUE(single_files.count("images/cylinder/bend/contact_sheet_side.png"));
  EXPECT_TRUE(single_files.count("images/cylinder/bend/contact_sheet_closeup.png"));
  EXPECT_TRUE(single_files.count("viewer/data/cylinder_bend.js"));
  EXPECT_FALSE(b["viewers"].empty());
  EXPECT_EQ(ccm_suite({"compare", runs.single.string(), merged.string()}).exit_code, 0);

  // The merged folder exists now: without --force it is kept.
  const auto again =
      ccm_suite({"merge", runs.shard1.string(), runs.shard2.string(), "--out", merged.string()});
  EXPECT_NE(again.exit_code, 0);
  EXPECT_NE(again.err.find(merged.string()), std::string::npos) << again.err;
}

TEST(ShardMerge, AMissingShardMakesAnIncompleteReportThatCompareRefuses) {
  const ShardedRuns runs = run_single_and_two_shards({"--methods", "lbs,dqs,ccm"});
  const fs::path merged = runs.folder / "merged";
  // Only shard 1 given: the units of shard 2 are named missing.
  const auto merge = ccm_suite({"merge", runs.shard1.string(), "--out", merged.string()});
  EXPECT_EQ(merge.exit_code, kExitIncomplete) << merge.err;
  EXPECT_NE(merge.err.find("INCOMPLETE"), std::string::npos) << merge.err;
  const json report = json::parse(read_text(merged / "report.json"));
  EXPECT_EQ(report["status"], "incomplete");
  const json part2 = json::parse(read_text(runs.shard2 / "report.json"));
  std::set<std::string> expected, missing;
  for (const json& run : part2["runs"])
    expected.insert(run["scene"].get<std::string>() + "/" + run["method"].get<std::string>() + "/" +
                    run["animation"].get<std::string>());
  for (const json& unit : report["missing_units"]) missing.insert(unit);
  EXPECT_EQ(missing, expected);
  for (const std::string& unit : expected)
    EXPECT_NE(merge.err.find(unit), std::string::npos) << unit;
  // An animation with a missing unit has no close-ups, heat maps or viewer (they need every
  // row); its contact sheets are drawn with that row blank.
  EXPECT_FALSE(report["contact_sheets"].empty());
  for (const json& unit : part2["runs"]) {
    const std::string scene = unit["scene"], animation = unit["animation"];
    EXPECT_FALSE(fs::exists(merged / "images" / scene / animation / "contact_sheet_closeup.png"))
        << scene << "/" << animation;
    for (const json& viewer : report["viewers"])
      EXPECT_FALSE(viewer["scene"] == scene && viewer["animation"] == animation)
          << scene << "/" << animation;
  }
  const std::string html = read_text(merged / "index.html");
  EXPECT_NE(html.find("INCOMPLETE"), std::string::npos);
  const std::string junit = read_text(merged / "junit.xml");
  for (const std::string& unit : expected)
    EXPECT_NE(junit.find("name=\"" + unit + "\"><failure"), std::string::npos) << unit;

  const auto compare = ccm_suite({"compare", runs.single.string(), merged.string()});
  EXPECT_EQ(compare.exit_code, kExitBadReport);
  EXPECT_NE(compare.err.find("INCOMPLETE"), std::string::npos) << compare.err;
  EXPECT_NE(
      ccm_suite({"baseline", "update", merged.string(), (runs.folder / "b").string()}).exit_code,
      0);
  EXPECT_FALSE(fs::exists(runs.folder / "b"));

  // A shard folder that does not exist is an error naming it, unless missing is allowed.
  const fs::path absent = runs.folder / "part3";
  const auto typo = ccm_suite({"merge", runs.shard1.string(), runs.shard2.string(), absent.string(),
                               "--out", (runs.folder / "m2").string()});
  EXPECT_EQ(typo.exit_code, kExitBadReport);
  EXPECT_NE(typo.err.find(absent.string()), std::string::npos) << typo.err;
  EXPECT_FALSE(fs::exists(runs.folder / "m2"));
  const auto allowed = ccm_suite({"merge", runs.shard1.string(), absent.string(), "--allow-missing",
                                  "--out", (runs.folder / "m3").string()});
  EXPECT_EQ(allowed.exit_code, kExitIncomplete) << allowed.err;
  EXPECT_NE(allowed.err.find(absent.string()), std::string::npos) << allowed.err;

  // A shard whose run failed left <folder>.failed (ReportFolder) and no folder: named so.
  fs::rename(runs.shard2, runs.shard2.string() + ".failed");
  const auto failed = ccm_suite({"merge", runs.shard1.string(), runs.shard2.string(),
                                 "--allow-missing", "--out", (runs.folder / "m4").string()});
  EXPECT_EQ(failed.exit_code, kExitIncomplete) << failed.err;
  EXPECT_NE(failed.err.find("the shard failed"), std::string::npos) << failed.err;
  const auto strict = ccm_suite({"merge", runs.shard1.string(), runs.shard2.string(), "--out",
                                 (runs.folder / "m5").string()});
  EXPECT_EQ(strict.exit_code, kExitBadReport) << strict.err;
  EXPECT_NE(strict.err.find("--allow-missing"), std::string::npos) << strict.err;
}

TEST(ShardMerge, PartsThatDoNotBelongTogetherAreRefused) {
  const ShardedRuns runs = run_single_and_two_shards({"--methods", "lbs,dqs", "--no-images"});
  const fs::path out = runs.folder / "merged";
  // The same shard twice.
  const auto twice =
      ccm_suite({"merge", runs.shard1.string(), runs.shard1.string(), "--out", out.string()});
  EXPECT_EQ(twice.exit_code, kExitBadReport);
  EXPECT_NE(twice.err.find("both shard 1 of 2"), std::string::npos) << twice.err;
  // A report that is not a shard.
  const auto whole =
      ccm_suite({"merge", runs.shard1.string(), runs.single.string(), "--out", out.string()});
  EXPECT_EQ(whole.exit_code, kExitBadReport);
  EXPECT_NE(whole.err.find("not a shard report"), std::string::npos) << whole.err;
  // A shard of another scenario (one method fewer).
  const fs::path other = runs.folder / "other";
  const auto run =
      ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(), "--methods",
                 "lbs", "--no-images", "--shard", "2/2", "--out", other.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto mixed =
      ccm_suite({"merge", runs.shard1.string(), other.string(), "--out", out.string()});
  EXPECT_EQ(mixed.exit_code, kExitBadReport);
  EXPECT_NE(mixed.err.find("not parts of the same run"), std::string::npos) << mixed.err;
  EXPECT_FALSE(fs::exists(out));

  // Bad --shard values name themselves and exit 2 before any work.
  for (const char* bad : {"3/2", "0/1", "x"}) {
    const auto result = ccm_suite({"run", "--scenario", testing::smoke_scenario().string(),
                                   "--shard", bad, "--out", (runs.folder / "bad").string()});
    EXPECT_EQ(result.exit_code, kExitUsage) << bad;
    EXPECT_NE(result.err.find(bad), std::string::npos) << result.err;
  }
  EXPECT_FALSE(fs::exists(runs.folder / "bad"));
}

}  // namespace
}  // namespace ccm::reports
