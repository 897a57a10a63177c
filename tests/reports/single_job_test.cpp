// The single-job commands (deform, render, validate) and the --rig shortcut of run.
#include <gtest/gtest.h>

#include <ccm/io/mesh_io.hpp>
#include <ccm/io/rig_export.hpp>
#include <ccm/renderers/image_io.hpp>
#include <ccm/reports/frame_label.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <nlohmann/json.hpp>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::ccm_suite;
using testing::fresh_folder;
namespace fs = std::filesystem;

TEST(SingleJob, DeformWritesTheFrameAndRefusesToOverwrite) {
  const fs::path out = fresh_folder() / "ccm_60.ply";
  const std::vector<std::string> args{"deform",  "--scenario", testing::smoke_scenario().string(),
                                      "--scene", "cylinder",   "--method",
                                      "ccm",     "--angle",    "60",
                                      "--out",   out.string()};
  const auto result = ccm_suite(args);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Mesh mesh = read_mesh(out);
  EXPECT_EQ(mesh.vertex_count(), 16u * 12u + 2u);
  // Bent: the far end of the tube has left the x axis.
  double max_y = 0.0;
  for (const Vec3& p : mesh.positions) max_y = std::max(max_y, std::abs(p.y()));
  EXPECT_GT(max_y, 1.0);
  EXPECT_EQ(ccm_suite(args).exit_code, kExitBadInput);  // exists, no --force
}

TEST(SingleJob, ValidatePrintsMetricsAsJson) {
  const auto result =
      ccm_suite({"--json", "validate", "--scenario", testing::smoke_scenario().string(), "--scene",
                 "cylinder", "--method", "lbs", "--frame", "0"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_NEAR(json["metrics"]["volume_ratio"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(json["metrics"]["self_intersections"].get<double>(), 0.0);
}

TEST(SingleJob, RenderWritesAPicture) {
  const fs::path out = fresh_folder() / "frame.png";
  const auto result =
      ccm_suite({"render", "--scenario", testing::smoke_scenario().string(), "--scene", "arm",
                 "--animation", "twist", "--method", "dqs", "--size", "40", "--out", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const render::Image image = render::read_image(out);
  EXPECT_EQ(image.width, 40);
  EXPECT_EQ(image.height, 40);
}

// `--method reference`: the reference shape itself, which the run's distance metrics measure
// against: validating it gives zero distance, and it keeps the volume LBS loses.
TEST(SingleJob, ReferenceMethodIsTheShapeTheDistancesAreMeasuredTo) {
  const std::string scenario = testing::smoke_scenario().string();
  auto metrics = [&](const std::string& method) {
    const auto result = ccm_suite({"--json", "validate", "--scenario", scenario, "--scene",
                                   "cylinder", "--method", method, "--angle", "120"});
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return nlohmann::json::parse(result.out)["metrics"];
  };
  const nlohmann::json reference = metrics("reference");
  const nlohmann::json lbs = metrics("lbs");
  EXPECT_EQ(reference["rms_to_reference"].get<double>(), 0.0);
  EXPECT_GT(lbs["rms_to_reference"].get<double>(), 0.01);
  // The smoke scenario's tissue has Poisson ratio 0.47 (smoke.toml): 1.5 % of the volume at
  // 120 degrees; the default 0.49 keeps it within 1 % (docs/validators.md).
  EXPECT_NEAR(reference["volume_ratio"].get<double>(), 1.0, 0.02);
  EXPECT_GT(reference["volume_ratio"].get<double>(), lbs["volume_ratio"].get<double>());

  const fs::path out = fresh_folder() / "reference_120.ply";
  const auto deform = ccm_suite({"deform", "--scenario", scenario, "--scene", "cylinder",
                                 "--method", "reference", "--angle", "120", "--out", out.string()});
  ASSERT_EQ(deform.exit_code, 0) << deform.err;
  const Mesh mesh = read_mesh(out);
  double max_y = 0.0;
  for (const Vec3& p : mesh.positions) max_y = std::max(max_y, std::abs(p.y()));
  EXPECT_GT(max_y, 1.0);  // bent, not the bind shape
}

TEST(SingleJob, BadFrameOrSceneIsAClearError) {
  const auto angle =
      ccm_suite({"validate", "--scenario", testing::smoke_scenario().string(), "--angle", "45"});
  EXPECT_EQ(angle.exit_code, kExitUsage);
  EXPECT_NE(angle.err.find("--angle: 45 is not a frame of cylinder/bend"), std::string::npos)
      << angle.err;
  const auto scene =
      ccm_suite({"validate", "--scenario", testing::smoke_scenario().string(), "--scene", "leg"});
  EXPECT_EQ(scene.exit_code, kExitUsage);
  EXPECT_NE(scene.err.find("'leg'"), std::string::npos) << scene.err;
  EXPECT_EQ(ccm_suite({"deform", "--method", "xyz", "--out", "x.ply"}).exit_code, kExitUsage);
}

TEST(RigShortcut, RunsEveryBaseMethodOnAnExportedRig) {
  const fs::path folder = fresh_folder();
  CylinderParams params;
  params.rings = 16;
  params.segments = 12;
  params.bend_first_deg = 0.0;
  params.bend_last_deg = 90.0;
  params.bend_step_deg = 45.0;
  const fs::path file = folder / "tube.gltf";
  export_rig_scene(file, make_cylinder_scene(params), Overwrite::kNo);
  const fs::path out = folder / "report";
  const auto result = ccm_suite({"--quiet", "run", "--rig", file.string(), "--out", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Report report = read_report_folder(out);
  // lbs, dqs, psd, ccm, cor, ddm (base_method_names()).
  ASSERT_EQ(report.runs.size(), 6u);
  for (const RunRecord& run : report.runs) {
    EXPECT_EQ(run.scene, "tube");
    EXPECT_GE(run.frames.size(), 2u);
    EXPECT_TRUE(run.frames.back().metrics.count("volume_ratio"));
    EXPECT_EQ(run.frames.back().images.count("side"), 1u);
  }
  // An imported clip's frames are named by their time (their angle is 0 for every frame).
  const RunRecord& run = report.runs.front();
  ASSERT_TRUE(is_clip(run));
  EXPECT_GT(run.frames.back().time_s, run.frames.front().time_s);
  const std::string html = testing::read_text(out / "index.html");
  EXPECT_NE(html.find(frame_label(run.frames.back(), true) + " (side)"), std::string::npos);
  EXPECT_EQ(html.find(" deg (side)"), std::string::npos);
  EXPECT_NE(testing::read_text(out / ("plots/tube_" + run.animation + "_volume_ratio.svg"))
                .find("time (s)"),
            std::string::npos);
}

TEST(FrameLabel, SweepsByAngleClipsByTime) {
  EXPECT_EQ(frame_label(30.0, 0.0, false), "30 deg");
  EXPECT_EQ(frame_label(0.0, 0.5333, true), "0.533 s");
  RunRecord sweep;
  sweep.frames.resize(2);
  sweep.frames[1].angle_deg = 45.0;
  EXPECT_FALSE(is_clip(sweep));
  sweep.frames[1].time_s = 1.0 / 30.0;
  EXPECT_TRUE(is_clip(sweep));
}

}  // namespace
}  // namespace ccm::reports

namespace ccm::reports {
namespace {

TEST(RigScenario, PathIsRelativeToTheScenarioAndOptionsAreChecked) {
  const fs::path folder = fresh_folder();
  CylinderParams params;
  params.rings = 16;
  params.segments = 12;
  params.bend_last_deg = 90.0;
  params.bend_step_deg = 45.0;
  fs::create_directories(folder / "rigs");
  export_rig_scene(folder / "rigs/tube.gltf", make_cylinder_scene(params), Overwrite::kNo);
  testing::write_text(folder / "rig.toml",
                      "methods = [\"lbs\", \"ccm\"]\n[[scene]]\nkind = \"rig\"\nname = \"tube\"\n"
                      "path = \"rigs/tube.gltf\"\nscale = 1.0\nframe_rate = 24.0\n"
                      "[images]\nwidth = 32\nheight = 32\n");
  const auto result = ccm_suite({"--quiet", "run", "--scenario", (folder / "rig.toml").string(),
                                 "--out", (folder / "report").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Report report = read_report_folder(folder / "report");
  ASSERT_EQ(report.runs.size(), 2u);
  EXPECT_EQ(report.runs[1].method, "ccm");
  EXPECT_TRUE(report.runs[1].sample_vertices.has_value());

  testing::write_text(folder / "bad.toml",
                      "[[scene]]\nkind = \"rig\"\npath = \"rigs/tube.gltf\"\nscale = -2.0\n");
  const auto bad = ccm_suite(
      {"run", "--scenario", (folder / "bad.toml").string(), "--out", (folder / "bad").string()});
  EXPECT_EQ(bad.exit_code, kExitBadScenario);
  EXPECT_NE(bad.err.find("bad.toml:4:"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("scene[0].scale"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace ccm::reports
