// `ccm-suite run` on the smoke scenario: a complete, schema-valid report folder with every
// scene x method x frame, written atomically.
#include <gtest/gtest.h>

#include <ccm/reports/report_json.hpp>
#include <ccm/reports/scenario.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::ccm_suite;
using testing::fresh_folder;
using testing::read_text;
namespace fs = std::filesystem;

// Frames per animation of the smoke scenario, from the scenario itself.
std::size_t sweep_frames(const AngleSweepSpec& sweep) {
  return static_cast<std::size_t>(
             std::ceil((sweep.last_deg - sweep.first_deg) / sweep.step_deg - 1e-9)) +
         1;
}

TEST(ReportRun, SmokeReportValidatesAndHoldsEverySceneMethodAndFrame) {
  const fs::path folder = fresh_folder();
  const fs::path out = folder / "report";
  const auto result =
      ccm_suite({"run", "--scenario", testing::smoke_scenario().string(), "--out", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;

  const std::string text = read_text(out / "report.json");
  const std::vector<std::string> problems = validate_against_report_schema(text);
  EXPECT_TRUE(problems.empty()) << problems.front();

  const Scenario scenario = load_scenario(testing::smoke_scenario());
  const Report report = read_report_folder(out);
  EXPECT_EQ(report.status, "complete");
  EXPECT_FALSE(report.git_revision.empty());
  EXPECT_GT(report.machine.cores, 0u);
  EXPECT_TRUE(report.machine.libraries.count("cgal"));
  std::set<std::string> expected, seen;
  for (const SceneSpec& scene : scenario.scenes)
    for (const std::string& animation : scene.animations)
      for (const std::string& method : scenario.methods)
        expected.insert(scene.name + "/" + method + "/" + animation);
  for (const RunRecord& run : report.runs) {
    seen.insert(run.key());
    const SceneSpec& spec = run.scene == "arm" ? scenario.scenes[1] : scenario.scenes[0];
    EXPECT_EQ(run.frames.size(), sweep_frames(run.animation == "twist" ? spec.twist : spec.bend))
        << run.key();
    EXPECT_EQ(run.sample_vertices.has_value(), run.method == "psd" || run.method == "ccm")
        << run.key();
    for (const FrameRecord& frame : run.frames) {
      for (const char* metric :
           {"volume_ratio", "self_intersections", "surface_distance_rms", "surface_distance_max",
            "rms_to_reference", "max_to_reference", "hausdorff_to_reference",
            "joint_min_distance_ratio", "max_dihedral_deg", "edge_strain_max", "edge_strain_rms"})
        EXPECT_TRUE(frame.metrics.count(metric)) << run.key() << " " << metric;
      // Each vertex's counterpart lies on the other surface, so the shape distance never exceeds
      // the vertex-to-vertex one.
      const std::optional<double> shape = frame.metrics.at("surface_distance_max");
      const std::optional<double> vertex = frame.metrics.at("max_to_reference");
      ASSERT_EQ(shape.has_value(), vertex.has_value()) << run.key();
      if (shape) {
        EXPECT_LE(*shape, *vertex + 1e-12) << run.key();
      }
      ASSERT_EQ(frame.images.count("side"), 1u) << run.key();
      EXPECT_TRUE(fs::exists(out / frame.images.at("side"))) << frame.images.at("side");
      EXPECT_GE(frame.frame_ms, 0.0);
    }
    // The bind pose is the bind mesh: volume ratio 1 at angle 0.
    ASSERT_FALSE(run.frames.empty());
    EXPECT_DOUBLE_EQ(run.frames.front().angle_deg, 0.0);
    EXPECT_NEAR(run.frames.front().metrics.at("volume_ratio").value_or(0.0), 1.0, 1e-6)
        << run.key();
  }
  EXPECT_EQ(seen, expected);
  EXPECT_EQ(report.runs.size(), expected.size());
  // Per scene and animation one sheet of every method, the close-up of its moving joint and the
  // heat maps of distance and strain; for each bend also the paper's Fig. 2 (LBS | PSD | CCM)
  // and Fig. 3 (CCM) at every 30 degrees.
  std::set<std::string> sheets;
  for (const ContactSheetRecord& sheet : report.contact_sheets) {
    EXPECT_TRUE(fs::exists(out / sheet.path)) << sheet.path;
    sheets.insert(sheet.scene + "/" + sheet.animation + "/" + sheet.view);
  }
  std::set<std::string> expected_sheets;
  for (const char* animation : {"cylinder/bend", "arm/bend", "arm/twist"})
    for (const char* view : {"side", "closeup", "heat_distance side", "heat_strain side"})
      expected_sheets.insert(std::string(animation) + "/" + view);
  for (const char* animation : {"cylinder/bend", "arm/bend"})
    for (const char* figure : {"paper_fig2 side", "paper_fig3 side"})
      expected_sheets.insert(std::string(animation) + "/" + figure);
  EXPECT_EQ(sheets, expected_sheets);
  // And one 3D viewer per scene and animation.
  std::set<std::string> viewers;
  for (const ViewerRecord& viewer : report.viewers) {
    EXPECT_TRUE(fs::exists(out / viewer.path)) << viewer.path;
    viewers.insert(viewer.scene + "/" + viewer.animation);
  }
  EXPECT_EQ(viewers, (std::set<std::string>{"cylinder/bend", "arm/bend", "arm/twist"}));
  EXPECT_FALSE(report.plots.empty());
  for (const std::string& plot : report.plots) {
    ASSERT_TRUE(fs::exists(out / plot)) << plot;
    EXPECT_NE(read_text(out / plot).find("<svg"), std::string::npos) << plot;
  }

  // junit.xml: one test case per scene x method x check; the smoke scenario sets no [checks]
  // or claims, so each gets the built-in four (frames, finite, volume, distance_to_reference).
  const std::string junit = read_text(out / "junit.xml");
  std::size_t testcases = 0;
  for (auto at = junit.find("<testcase"); at != std::string::npos;
       at = junit.find("<testcase", at + 1))
    ++testcases;
  EXPECT_EQ(testcases, scenario.scenes.size() * scenario.methods.size() * 4);
  EXPECT_EQ(report.checks.size(), testcases);
  EXPECT_NE(read_text(out / "index.html").find("Summary"), std::string::npos);
  // Nothing left beside the report: no temporary or failed folder.
  for (const auto& entry : fs::directory_iterator(folder))
    EXPECT_EQ(entry.path().filename(), "report") << entry.path();
}

TEST(ReportRun, RefusesAnExistingFolderWithoutForce) {
  const fs::path out = fresh_folder() / "report";
  fs::create_directories(out);
  testing::write_text(out / "keep.txt", "old");
  const auto refused = ccm_suite({"run", "--scenario", testing::smoke_scenario().string(), "--out",
                                  out.string(), "--methods", "lbs", "--no-images"});
  EXPECT_EQ(refused.exit_code, kExitBadInput);
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  EXPECT_TRUE(fs::exists(out / "keep.txt"));
  const auto forced =
      ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(), "--out",
                 out.string(), "--methods", "lbs", "--no-images", "--force"});
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_FALSE(fs::exists(out / "keep.txt"));
  EXPECT_TRUE(fs::exists(out / "report.json"));
  EXPECT_TRUE(forced.out.empty()) << forced.out;
}

TEST(ReportRun, FailedRunLeavesAnExplicitFailedFolderAndNoReport) {
  const fs::path folder = fresh_folder();
  testing::write_text(
      folder / "missing_rig.toml",
      "[[scene]]\nkind = \"rig\"\nname = \"ghost\"\npath = \"no_such_file.gltf\"\n");
  const fs::path out = folder / "report";
  const auto result = ccm_suite(
      {"run", "--scenario", (folder / "missing_rig.toml").string(), "--out", out.string()});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("no_such_file.gltf"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(out));
  const fs::path failed = folder / "report.failed";
  ASSERT_TRUE(fs::exists(failed / "FAILED.txt"));
  const nlohmann::json json = nlohmann::json::parse(read_text(failed / "report.json"));
  EXPECT_EQ(json["status"], "failed");
  // A failed report is never accepted as a report to compare with.
  EXPECT_EQ(ccm_suite({"compare", failed.string(), failed.string()}).exit_code, kExitBadReport);
}

TEST(ReportRun, JsonOutputAndTimingSplit) {
  const fs::path out = fresh_folder() / "report";
  const auto result = ccm_suite({"--json", "run", "--scenario", testing::smoke_scenario().string(),
                                 "--out", out.string(), "--scenes", "cylinder", "--threads", "1"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["status"], "complete");
  EXPECT_EQ(json["runs"], 4);
  for (const char* stage : {"deform", "reference", "validate", "render", "write", "total"})
    EXPECT_GE(json["timing_s"][stage].get<double>(), 0.0) << stage;
  EXPECT_EQ(read_report_folder(out).machine.threads, 1);
}

TEST(ReportRun, ProgressLinesWhenNotATerminal) {
  const fs::path out = fresh_folder() / "report";
  const auto result =
      ccm_suite({"run", "--scenario", testing::smoke_scenario().string(), "--out", out.string(),
                 "--scenes", "cylinder", "--methods", "lbs,ccm", "--no-images"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("cylinder/bend/ccm frame 3/3 deform"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("ETA"), std::string::npos);
  EXPECT_EQ(result.err.find('\r'), std::string::npos);      // no bar redraws in a log
  EXPECT_NE(result.out.find("deform"), std::string::npos);  // the timing split
}

TEST(ReportSchema, CheckerRejectsViolations) {
  EXPECT_FALSE(validate_against_report_schema("{\"schema_version\": 1}").empty());
  EXPECT_FALSE(validate_against_report_schema("{").empty());
  Report report;
  report.runs.push_back({});
  report.runs[0].method = "lbs";
  const std::string valid = report_to_json_text(report);
  EXPECT_TRUE(validate_against_report_schema(valid).empty());
  nlohmann::json wrong = nlohmann::json::parse(valid);
  wrong["runs"][0]["method"] = "xyz";
  wrong["runs"][0]["vertex_count"] = -3;
  wrong["extra"] = true;
  const auto problems = validate_against_report_schema(wrong.dump());
  EXPECT_EQ(problems.size(), 3u);
}

}  // namespace
}  // namespace ccm::reports

namespace ccm::reports {
namespace {

// report.json without what may differ between runs: the timings (frame_ms, timing_s), when
// and where it ran (created_utc, machine: cores, threads, ...).
std::string without_timing(const fs::path& report_json) {
  nlohmann::json json = nlohmann::json::parse(read_text(report_json));
  // The reference cache's hits and misses differ too: the first run fills the cache, the next
  // ones read it, so the comparison also checks that a cached reference equals a solved one.
  for (const char* key : {"created_utc", "machine", "timing_s", "reference_cache"}) {
    EXPECT_TRUE(json.contains(key)) << key;
    json.erase(key);
  }
  for (auto& run : json["runs"])
    for (auto& frame : run["frames"]) frame.erase("frame_ms");
  return json.dump(1);
}

// Every file of a report folder but those holding timings (index.html, junit.xml, the
// frame_ms plots; report.json is compared without them): images, contact sheets, plots.
std::map<std::string, std::string> report_files(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string name = fs::relative(entry.path(), folder).string();
    if (entry.is_regular_file() && name != "report.json" && name != "index.html" &&
        name != "junit.xml" && !name.ends_with("_ms.svg"))
      files[name] = read_text(entry.path());
  }
  return files;
}

// Determinism: the smoke scenario with 1 thread, with 2 threads and with 2 threads again
// gives the same report.json (every metric, null reason, check and warning; timing, machine
// and reference-cache fields aside) and the same bytes in every picture and plot.
TEST(ReportRun, SameReportAndImagesWithOneOrTwoThreadsAndAcrossRuns) {
  const fs::path folder = fresh_folder();
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"1", "threads1"}, {"2", "threads2"}, {"2", "threads2-again"}};
  for (const auto& [threads, name] : runs)
    ASSERT_EQ(ccm_suite({"--quiet", "--threads", threads, "run", "--scenario",
                         testing::smoke_scenario().string(), "--out", (folder / name).string()})
                  .exit_code,
              0);
  const std::string first_json = without_timing(folder / runs[0].second / "report.json");
  const auto first_files = report_files(folder / runs[0].second);
  std::size_t pictures = 0;
  for (const auto& [name, bytes] : first_files) pictures += name.ends_with(".png");
  EXPECT_GT(pictures, 40u);  // every frame and contact sheet
  EXPECT_EQ(read_report_folder(folder / runs[0].second).machine.threads, 1);
  EXPECT_EQ(read_report_folder(folder / runs[1].second).machine.threads, 2);
  for (std::size_t r = 1; r < runs.size(); ++r) {
    const fs::path other = folder / runs[r].second;
    const std::string json = without_timing(other / "report.json");
    if (json != first_json) {
      std::size_t at = 0;
      while (at < json.size() && at < first_json.size() && json[at] == first_json[at]) ++at;
      const std::size_t from = at < 200 ? 0 : at - 200;
      ADD_FAILURE() << runs[r].second << "/report.json differs from " << runs[0].second
                    << " at byte " << at << ":\n"
                    << first_json.substr(from, 300) << "\n---\n"
                    << json.substr(from, 300);
    }
    const auto files = report_files(other);
    ASSERT_EQ(files.size(), first_files.size()) << runs[r].second;
    for (const auto& [name, bytes] : first_files) {
      const auto it = files.find(name);
      ASSERT_NE(it, files.end()) << runs[r].second << " has no " << name;
      EXPECT_TRUE(it->second == bytes) << runs[r].second << "/" << name << " differs";
    }
  }
}

}  // namespace
}  // namespace ccm::reports
