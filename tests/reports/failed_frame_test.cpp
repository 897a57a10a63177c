// Faults while running: a frame whose reference, deformation, validation or rendering throws
// is a failed frame of a complete report (stage and reason in report.json, red in index.html,
// a failure in junit.xml, null metrics), the rest of the matrix runs, `run` exits with
// kExitFramesFailed, and `compare` calls a newly failed frame a regression. The faults are
// injected through the command line's test seam (CommandLineHooks), which the program never
// sets.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/report_comparison.hpp>
#include <ccm/reports/report_json.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "report_test_support.hpp"

namespace ccm::reports {

// Test names and ctest listings show the stage, not its bytes.
void PrintTo(FrameStage stage, std::ostream* out) {
  *out << to_string(stage);
}

namespace {

using testing::ccm_suite;
using testing::fresh_folder;
using testing::read_text;
namespace fs = std::filesystem;

constexpr const char* kFault = "injected fault: the validator ran out of luck";

// Throws at `stage` of frame 1 of the cylinder's bend for `method` (any method at the
// reference stage, which has none).
CommandLineHooks fault_at(FrameStage stage, const std::string& method) {
  CommandLineHooks hooks;
  hooks.before_frame_stage = [stage, method](const FrameStageEvent& event) {
    if (event.stage == stage && event.frame == 1 && event.scene == "cylinder" &&
        event.animation == "bend" && (stage == FrameStage::kReference || event.method == method))
      throw std::runtime_error(kFault);
  };
  return hooks;
}

testing::CommandResult run_cylinder(const fs::path& out, const CommandLineHooks& hooks = {}) {
  return ccm_suite({"run", "--scenario", testing::smoke_scenario().string(), "--out", out.string(),
                    "--scenes", "cylinder", "--methods", "lbs,ccm"},
                   hooks);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class FailedFrame : public ::testing::TestWithParam<FrameStage> {};

TEST_P(FailedFrame, IsRecordedWithItsStageAndTheRestOfTheMatrixRuns) {
  const FrameStage stage = GetParam();
  const fs::path out = fresh_folder() / "report";
  const auto result = run_cylinder(out, fault_at(stage, "ccm"));
  EXPECT_EQ(result.exit_code, kExitFramesFailed) << result.err;
  // The reference is shared: its failure fails frame 1 of every method.
  const std::size_t expected_failures = stage == FrameStage::kReference ? 2 : 1;
  EXPECT_NE(result.out.find(fmt::format("{} failed;", expected_failures)), std::string::npos)
      << result.out;
  EXPECT_NE(result.err.find("FAILED frame cylinder/ccm/bend frame 1 (60 deg) at the " +
                            std::string(to_string(stage)) + " stage: " + kFault),
            std::string::npos)
      << result.err;

  // A complete, schema-valid report that says how many frames failed.
  const std::string text = read_text(out / "report.json");
  EXPECT_TRUE(validate_against_report_schema(text).empty());
  const nlohmann::json json = nlohmann::json::parse(text);
  EXPECT_EQ(json["status"], "complete");
  EXPECT_EQ(json["failed_frames"], expected_failures);
  const Report report = read_report_folder(out);
  ASSERT_EQ(report.runs.size(), 2u);
  for (const RunRecord& run : report.runs) {
    ASSERT_EQ(run.frames.size(), 3u) << run.key();
    for (const FrameRecord& frame : run.frames) {
      const bool should_fail =
          frame.index == 1 && (run.method == "ccm" || stage == FrameStage::kReference);
      ASSERT_EQ(frame.failed(), should_fail) << run.key() << " frame " << frame.index;
      if (should_fail) {
        EXPECT_EQ(frame.failed_stage, to_string(stage));
        EXPECT_EQ(frame.error, kFault);
        // Null metrics, never a made-up number, each with the failure as its reason.
        EXPECT_GE(frame.metrics.size(), 10u);
        for (const auto& [name, value] : frame.metrics) {
          EXPECT_FALSE(value.has_value()) << name;
          EXPECT_NE(frame.null_reasons.at(name).find(kFault), std::string::npos) << name;
        }
        EXPECT_TRUE(frame.images.empty());
      } else {
        // Every other frame was measured and rendered as usual.
        EXPECT_TRUE(frame.metrics.at("volume_ratio").has_value()) << run.key() << frame.index;
        EXPECT_TRUE(frame.metrics.at("rms_to_reference").has_value()) << run.key();
        ASSERT_EQ(frame.images.count("side"), 1u) << run.key() << " frame " << frame.index;
        EXPECT_TRUE(fs::exists(out / frame.images.at("side")));
      }
    }
  }
  const auto frames_check = [&](const std::string& method) {
    for (const CheckRecord& check : report.checks)
      if (check.method == method && check.check == "frames") return check;
    ADD_FAILURE() << "no frames check for " << method;
    return CheckRecord{};
  };
  EXPECT_EQ(frames_check("ccm").outcome, CheckOutcome::kFail);
  EXPECT_NE(frames_check("ccm").message.find("1 of 3 frames failed: bend @ 60 deg"),
            std::string::npos)
      << frames_check("ccm").message;
  EXPECT_EQ(frames_check("lbs").outcome == CheckOutcome::kPass, stage != FrameStage::kReference);

  // junit.xml: a failure of its own type per scene x method with failed frames.
  const std::string junit = read_text(out / "junit.xml");
  EXPECT_EQ(count(junit, "type=\"frame_failed\""), expected_failures) << junit;
  EXPECT_NE(junit.find(kFault), std::string::npos);
  // index.html: the failed-frames table and a red box in place of the picture.
  const std::string html = read_text(out / "index.html");
  EXPECT_NE(html.find(fmt::format("{} of 6 frames FAILED", expected_failures)), std::string::npos);
  EXPECT_EQ(count(html, "class=\"failed-frame\""), expected_failures);
  EXPECT_NE(html.find(kFault), std::string::npos);
  // The contact sheets were still written (the failed frame's cell stays blank).
  EXPECT_FALSE(report.contact_sheets.empty());
  for (const ContactSheetRecord& sheet : report.contact_sheets)
    EXPECT_TRUE(fs::exists(out / sheet.path)) << sheet.path;
}

INSTANTIATE_TEST_SUITE_P(EveryStage, FailedFrame,
                         ::testing::Values(FrameStage::kReference, FrameStage::kDeform,
                                           FrameStage::kValidate, FrameStage::kRender),
                         [](const ::testing::TestParamInfo<FrameStage>& info) {
                           return std::string(to_string(info.param));
                         });

// Pictures are written on TBB tasks while the run renders on: one that cannot be written still
// fails its frame at the render stage, as if it had been written inline (no image in the
// record, a blank cell in the sheet), and the report is the same with one or two threads.
// The hook puts a folder where the picture's file goes (the staging folder is the report's
// sibling named after the process), so that moving the finished file into place fails.
TEST(FailedFrame, APictureThatCannotBeWrittenFailsItsFrameTheSameWithOneOrTwoThreads) {
  const fs::path folder = fresh_folder();
  std::map<std::string, std::string> reports;
  for (const char* threads : {"1", "2"}) {
    const fs::path out = folder / fmt::format("threads{}", threads);
    CommandLineHooks hooks;
    hooks.before_frame_stage = [&](const FrameStageEvent& event) {
      if (event.stage != FrameStage::kRender || event.method != "ccm" || event.frame != 1) return;
      const fs::path staging =
          out.parent_path() / fmt::format("threads{}.partial-{}", threads, ::getpid());
      fs::create_directories(staging / "images/cylinder/bend/ccm/side_001.png/in-the-way");
    };
    const auto result =
        ccm_suite({"--threads", threads, "run", "--scenario", testing::smoke_scenario().string(),
                   "--out", out.string(), "--scenes", "cylinder", "--methods", "lbs,ccm"},
                  hooks);
    ASSERT_EQ(result.exit_code, kExitFramesFailed) << result.err;
    const Report report = read_report_folder(out);
    ASSERT_EQ(report.runs.size(), 2u);
    for (const RunRecord& run : report.runs)
      for (const FrameRecord& frame : run.frames) {
        const bool should_fail = run.method == "ccm" && frame.index == 1;
        ASSERT_EQ(frame.failed(), should_fail) << run.key() << " frame " << frame.index;
        if (should_fail) {
          EXPECT_EQ(frame.failed_stage, "render");
          EXPECT_NE(frame.error.find("side_001.png"), std::string::npos) << frame.error;
          EXPECT_TRUE(frame.images.empty());
        } else {
          ASSERT_EQ(frame.images.count("side"), 1u) << run.key() << " frame " << frame.index;
          EXPECT_TRUE(fs::is_regular_file(out / frame.images.at("side")));
        }
      }
    EXPECT_FALSE(report.contact_sheets.empty());
    for (const ContactSheetRecord& sheet : report.contact_sheets)
      EXPECT_TRUE(fs::is_regular_file(out / sheet.path)) << sheet.path;
    nlohmann::json json = nlohmann::json::parse(read_text(out / "report.json"));
    for (const char* key : {"created_utc", "machine", "timing_s", "reference_cache"})
      json.erase(key);
    for (auto& run : json["runs"])
      for (auto& frame : run["frames"]) frame.erase("frame_ms");
    // The error names the file, in this run's folder.
    std::string text = json.dump(1);
    for (auto at = text.find(out.filename().string()); at != std::string::npos;
         at = text.find(out.filename().string(), at))
      text.replace(at, out.filename().string().size(), "threadsN");
    reports[threads] = text;
    // The sheet's cell of the failed frame is blank: the sheets are the same bytes too.
    reports[std::string(threads) + " sheet"] =
        read_text(out / "images/cylinder/bend/contact_sheet_side.png");
  }
  EXPECT_TRUE(reports.at("1") == reports.at("2"));
  EXPECT_TRUE(reports.at("1 sheet") == reports.at("2 sheet"));
}

TEST(FailedFrameCompare, NewlyFailedIsARegressionStillFailingIsNot) {
  const fs::path folder = fresh_folder();
  const fs::path clean = folder / "clean", failed = folder / "failed";
  ASSERT_EQ(run_cylinder(clean).exit_code, kExitSuccess);
  ASSERT_EQ(run_cylinder(failed, fault_at(FrameStage::kValidate, "ccm")).exit_code,
            kExitFramesFailed);

  const auto regressed = ccm_suite({"compare", clean.string(), failed.string()});
  EXPECT_EQ(regressed.exit_code, kExitRegression) << regressed.out << regressed.err;
  EXPECT_NE(regressed.out.find("REGRESSION failed frame cylinder/ccm/bend frame 1 (60 deg) at the "
                               "validate stage: " +
                               std::string(kFault)),
            std::string::npos)
      << regressed.out;
  const nlohmann::json json = nlohmann::json::parse(read_text(failed / "compare.json"));
  EXPECT_EQ(json["regressions"], 1);  // the failure only, not each of its null metrics
  ASSERT_EQ(json["failed_frames"].size(), 1u);
  EXPECT_EQ(json["failed_frames"][0]["verdict"], "regression");
  EXPECT_EQ(json["failed_frames"][0]["stage"], "validate");
  EXPECT_NE(read_text(failed / "index.html").find("failed (REGRESSION)"), std::string::npos);

  // Failed in both: known, not a new regression. Failed only in the baseline: recovered.
  const auto still = ccm_suite({"compare", failed.string(), failed.string()});
  EXPECT_EQ(still.exit_code, kExitSuccess) << still.out;
  EXPECT_NE(still.out.find("still failing"), std::string::npos) << still.out;
  const auto recovered = ccm_suite({"compare", failed.string(), clean.string()});
  EXPECT_EQ(recovered.exit_code, kExitSuccess) << recovered.out;
  EXPECT_NE(recovered.out.find("recovered"), std::string::npos) << recovered.out;

  // A report with failed frames never becomes the baseline.
  const auto update = ccm_suite({"baseline", "update", failed.string(), (folder / "b").string()});
  EXPECT_NE(update.exit_code, kExitSuccess);
  EXPECT_NE(update.err.find("1 frames failed"), std::string::npos) << update.err;
  EXPECT_FALSE(fs::exists(folder / "b"));
}

TEST(FailedFrameCompare, ANewRunWithAFailedFrameIsARegression) {
  const Report baseline;
  Report current;
  RunRecord run;
  run.scene = "cylinder";
  run.method = "lbs";
  run.animation = "bend";
  FrameRecord frame;
  frame.failed_stage = "deform";
  frame.error = kFault;
  run.frames.push_back(frame);
  current.runs.push_back(run);
  const ComparisonResult result = compare_reports(baseline, "a", current, "b", Tolerances{});
  ASSERT_EQ(result.failed_frames.size(), 1u);
  EXPECT_TRUE(result.failed_frames[0].regression());
  EXPECT_EQ(result.regression_count(), 1u);
}

// report.json round trip of a failed frame, and a report whose count contradicts its frames.
TEST(FailedFrameJson, RoundTripsAndRejectsAWrongCount) {
  Report report;
  RunRecord run;
  run.scene = "cylinder";
  run.method = "lbs";
  run.animation = "bend";
  FrameRecord ok, failed;
  ok.metrics["volume_ratio"] = 1.0;
  failed.index = 1;
  failed.failed_stage = "render";
  failed.error = kFault;
  failed.metrics["volume_ratio"] = std::nullopt;
  run.frames = {ok, failed};
  report.runs.push_back(run);
  const std::string text = report_to_json_text(report);
  EXPECT_TRUE(validate_against_report_schema(text).empty());
  const Report back = report_from_json_text(text, "report.json");
  EXPECT_EQ(back.failed_frame_count(), 1u);
  EXPECT_EQ(back.runs[0].frames[1].failed_stage, "render");
  EXPECT_EQ(back.runs[0].frames[1].error, kFault);
  EXPECT_FALSE(back.runs[0].frames[0].failed());

  nlohmann::json wrong = nlohmann::json::parse(text);
  wrong["failed_frames"] = 0;
  EXPECT_THROW(report_from_json_text(wrong.dump(), "report.json"), ReportError);
  wrong = nlohmann::json::parse(text);
  wrong["runs"][0]["frames"][1]["error"]["stage"] = "lunch";
  EXPECT_FALSE(validate_against_report_schema(wrong.dump()).empty());
}

}  // namespace
}  // namespace ccm::reports
