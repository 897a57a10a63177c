// The reference stage of `ccm-suite run`: the elastic reference's disk cache (a second run
// reads the same numbers bit for bit, a changed setting misses), the reference's own figures
// in every frame, and a reference that cannot be built leaving its metrics null with the
// reason instead of failing the run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <ccm/core/skin_weights.hpp>
#include <ccm/io/mesh_io.hpp>
#include <ccm/io/rig_export.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/scenes/cylinder_scene.hpp>

#include "../validators/validator_fixtures.hpp"  // soft_weighted_cylinder
#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::ccm_suite;
using testing::CommandResult;
using testing::fresh_folder;
using ::testing::HasSubstr;
using testing::write_text;
namespace fs = std::filesystem;

// One small cylinder, two methods, three frames: seconds even under the sanitizers.
constexpr const char* kTinyScenario = R"(name = "tiny"
methods = ["lbs", "dqs"]
[[scene]]
name = "cylinder"
kind = "cylinder"
rings = 16
segments = 12
animations = ["bend"]
bend = { first_deg = 0.0, last_deg = 90.0, step_deg = 45.0 }
)";

// With coarse tets (cell_size in limb radii), the elastic reference in about a second.
std::string tiny_scenario(double cell_size) {
  return std::string(kTinyScenario) + "[reference]\ncell_size = " + std::to_string(cell_size) +
         "\n";
}

const char* const kReferenceMetrics[] = {
    "reference_volume_ratio", "reference_self_intersections", "reference_joint_min_distance_ratio",
    "reference_iterations",   "reference_residual",           "reference_inverted_tets"};

CommandResult run(const fs::path& scenario, const fs::path& out, const fs::path& cache) {
  return ccm_suite({"--quiet", "run", "--scenario", scenario.string(), "--out", out.string(),
                    "--no-images", "--cache-dir", cache.string()});
}

TEST(ReferenceStage, SecondRunReadsTheCacheBitForBitAndAChangedSettingMisses) {
  const fs::path folder = fresh_folder();
  const fs::path scenario = folder / "tiny.toml";
  write_text(scenario, tiny_scenario(0.5));
  const fs::path cache = folder / "cache";
  ASSERT_EQ(run(scenario, folder / "cold", cache).exit_code, 0);
  ASSERT_EQ(run(scenario, folder / "warm", cache).exit_code, 0);
  const Report cold = read_report_folder(folder / "cold");
  const Report warm = read_report_folder(folder / "warm");
  EXPECT_EQ(cold.reference_cache.hits, 0u);
  EXPECT_EQ(cold.reference_cache.misses, 1u);
  EXPECT_EQ(warm.reference_cache.hits, 1u);
  EXPECT_EQ(warm.reference_cache.misses, 0u);
  EXPECT_GT(cold.times.reference_solve_s, 0.0);
  EXPECT_EQ(warm.times.reference_solve_s, 0.0);
  EXPECT_EQ(warm.times.reference_mesh_s, 0.0);
  ASSERT_EQ(cold.runs.size(), warm.runs.size());
  for (std::size_t r = 0; r < cold.runs.size(); ++r)
    for (std::size_t f = 0; f < cold.runs[r].frames.size(); ++f) {
      const FrameRecord& a = cold.runs[r].frames[f];
      const FrameRecord& b = warm.runs[r].frames[f];
      EXPECT_EQ(a.metrics, b.metrics) << cold.runs[r].key() << " frame " << f;
      for (const char* name : kReferenceMetrics)
        EXPECT_TRUE(a.metrics.at(name).has_value()) << name << " frame " << f;
    }

  write_text(scenario, tiny_scenario(0.45));
  ASSERT_EQ(run(scenario, folder / "finer", cache).exit_code, 0);
  const Report changed = read_report_folder(folder / "finer");
  EXPECT_EQ(changed.reference_cache.hits, 0u);
  EXPECT_EQ(changed.reference_cache.misses, 1u);

  // A solver setting reaches the solve: a compressible tissue misses the cache and keeps less
  // volume at 90 degrees than the default's.
  write_text(scenario, tiny_scenario(0.5) + "poisson_ratio = 0.2\n");
  ASSERT_EQ(run(scenario, folder / "soft", cache).exit_code, 0);
  const Report soft = read_report_folder(folder / "soft");
  EXPECT_EQ(soft.reference_cache.misses, 1u);
  const auto volume_at_90 = [](const Report& report) {
    return *report.runs.front().frames.back().metrics.at("reference_volume_ratio");
  };
  EXPECT_LT(volume_at_90(soft), volume_at_90(cold) - 1e-3);
}

TEST(ReferenceStage, NoCacheSolvesAndReportsTheCacheOff) {
  const fs::path folder = fresh_folder();
  const fs::path scenario = folder / "tiny.toml";
  write_text(scenario, tiny_scenario(0.5));
  const auto result = ccm_suite({"--quiet", "run", "--scenario", scenario.string(), "--out",
                                 (folder / "out").string(), "--no-images", "--no-cache"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Report report = read_report_folder(folder / "out");
  EXPECT_EQ(report.reference_cache.folder, "");
  EXPECT_EQ(report.reference_cache.hits + report.reference_cache.misses, 0u);
  EXPECT_GT(report.times.reference_solve_s, 0.0);
}

// Every vertex soft-weighted (no weight >= 0.99): the surface ARAP has nothing to anchor.
// The run used to fail in the reference stage; now the methods run and the reference
// metrics are null with the reason, counted as a warning. The elastic reference places its
// cores by the bones' geometry, not by weights, so it still builds.
TEST(ReferenceStage, SoftWeightedRigRunsToCompletionWithNullReferenceMetrics) {
  const fs::path folder = fresh_folder();
  CylinderParams params;
  params.rings = 12;
  params.segments = 8;
  const fs::path rig = folder / "soft.gltf";
  export_rig_scene(rig, ccm::testing::soft_weighted_cylinder(params), Overwrite::kNo);
  for (const std::string kind : {"surface_arap", "elastic"}) {
    const fs::path scenario = folder / (kind + ".toml");
    write_text(scenario,
               "methods = [\"lbs\", \"psd\"]\n[[scene]]\nname = \"soft\"\nkind = "
               "\"rig\"\npath = \"soft.gltf\"\n[reference]\ncell_size = 0.5\nkind = \"" +
                   kind + "\"\n");
    const fs::path out = folder / kind;
    const auto result = run(scenario, out, folder / "cache");
    ASSERT_EQ(result.exit_code, 0) << kind << ": " << result.err;
    const Report report = read_report_folder(out);
    ASSERT_FALSE(report.runs.empty());
    const bool expect_reference = kind == "elastic";
    std::size_t unavailable = 0;
    for (const auto& [name, count] : report.warnings)
      if (name.find("reference_unavailable") != std::string::npos) unavailable += count;
    EXPECT_EQ(unavailable > 0, !expect_reference) << kind;
    std::size_t with_reference = 0;
    for (const RunRecord& r : report.runs)
      for (const FrameRecord& frame : r.frames) {
        EXPECT_FALSE(frame.failed()) << kind << " " << frame.error;
        EXPECT_TRUE(frame.metrics.at("volume_ratio").has_value()) << kind;
        const bool has = frame.metrics.at("reference_volume_ratio").has_value();
        EXPECT_EQ(frame.metrics.at("rms_to_reference").has_value(), has) << kind;
        if (has) ++with_reference;
        // The elastic one past the bend its soft joint carries (docs/validators.md) is null
        // as not converged, never silently kept.
        if (expect_reference && !has) {
          EXPECT_THAT(frame.null_reasons.at("reference_volume_ratio"),
                      HasSubstr("did not converge"));
        }
        if (!expect_reference) {
          EXPECT_FALSE(has) << kind;
        }
        if (!expect_reference) {
          EXPECT_THAT(frame.null_reasons.at("rms_to_reference"), HasSubstr("no reference"));
          EXPECT_THAT(frame.null_reasons.at("reference_volume_ratio"),
                      HasSubstr("nothing to anchor"));
        }
      }
    if (expect_reference) {
      EXPECT_GT(with_reference, 0u);
    }
  }
}

TEST(ReferenceStage, UserMeshesAreTheReferenceAndAMismatchNamesTheFile) {
  const fs::path folder = fresh_folder();
  CylinderParams params;
  params.rings = 16;
  params.segments = 12;
  const Scene scene = make_cylinder_scene(params);
  Mesh sculpt = scene.rig.bind_mesh;
  for (Vec3& p : sculpt.positions) p.y() += 0.01;
  for (const char* name : {"a.obj", "b.obj", "c.obj"})
    write_mesh(folder / name, sculpt, Overwrite::kNo);
  const std::string head = R"(methods = ["lbs"]
[[scene]]
name = "cylinder"
kind = "cylinder"
rings = 16
segments = 12
animations = ["bend"]
bend = { first_deg = 0.0, last_deg = 120.0, step_deg = 60.0 }
[reference]
kind = "meshes"
)";
  const fs::path scenario = folder / "sculpts.toml";
  write_text(scenario, head + "meshes = [\"a.obj\", \"b.obj\", \"c.obj\"]\n");
  ASSERT_EQ(run(scenario, folder / "out", folder / "cache").exit_code, 0);
  const Report report = read_report_folder(folder / "out");
  const FrameRecord& rest = report.runs.front().frames.front();
  // OBJ keeps about 7 significant digits.
  EXPECT_NEAR(*rest.metrics.at("rms_to_reference"), 0.01 / scene.rig.limb_radius, 1e-6);
  EXPECT_FALSE(rest.metrics.at("reference_iterations").has_value());

  CylinderParams smaller = params;
  smaller.rings = 8;
  write_mesh(folder / "b.obj", make_cylinder_scene(smaller).rig.bind_mesh, Overwrite::kYes);
  const auto bad = run(scenario, folder / "bad", folder / "cache");
  EXPECT_EQ(bad.exit_code, kExitBadInput);
  EXPECT_THAT(bad.err, HasSubstr((folder / "b.obj").string() + ": reference mesh has"));

  write_text(scenario, head + "meshes = [\"a.obj\", \"c.obj\"]\n");
  const auto short_list = run(scenario, folder / "short", folder / "cache");
  EXPECT_EQ(short_list.exit_code, kExitBadInput);
  EXPECT_THAT(short_list.err, HasSubstr("lists 2 files"));
}

// A budget far below what the tets and the solve take ([reference] budget_s = 0.001): every
// reference figure of the clip is null with the reason "reference_budget", a warning counts
// it, nothing is cached, and the methods still run: their own metrics and pictures are there,
// and CCM's sample, which has no reference shape either, falls back to DQS with a warning.
TEST(ReferenceStage, ATinyBudgetLeavesTheClipWithoutReferenceAndTheMethodsRun) {
  const fs::path folder = fresh_folder();
  const fs::path scenario = folder / "budget.toml";
  write_text(scenario, std::string(R"(name = "budget"
methods = ["lbs", "ccm"]
[[scene]]
name = "cylinder"
kind = "cylinder"
rings = 16
segments = 12
animations = ["bend"]
bend = { first_deg = 0.0, last_deg = 120.0, step_deg = 60.0 }
[images]
width = 96
height = 96
[reference]
cell_size = 0.5
budget_s = 0.001
)"));
  const fs::path cache = folder / "cache";
  const fs::path out = folder / "out";
  const auto result = ccm_suite({"--quiet", "run", "--scenario", scenario.string(), "--out",
                                 out.string(), "--cache-dir", cache.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Report report = read_report_folder(out);
  ASSERT_EQ(report.runs.size(), 2u);
  EXPECT_GE(report.warnings.at("cylinder/reference_budget"), 1u);
  EXPECT_GE(report.runs[1].warnings.at("sample_from_dqs"), 1u);  // ccm
  for (const RunRecord& r : report.runs)
    for (const FrameRecord& frame : r.frames) {
      EXPECT_FALSE(frame.failed()) << frame.error;
      for (const char* name :
           {"surface_distance_rms", "surface_distance_max", "rms_to_reference", "max_to_reference",
            "hausdorff_to_reference", "reference_volume_ratio", "reference_iterations"}) {
        EXPECT_FALSE(frame.metrics.at(name).has_value()) << r.key() << " " << name;
        EXPECT_THAT(frame.null_reasons.at(name), ::testing::StartsWith("reference_budget"))
            << r.key() << " " << name;
      }
      EXPECT_TRUE(frame.metrics.at("volume_ratio").has_value()) << r.key();
      EXPECT_TRUE(frame.metrics.at("edge_strain_max").has_value()) << r.key();
      ASSERT_EQ(frame.images.count("side"), 1u) << r.key();
      EXPECT_TRUE(fs::exists(out / frame.images.at("side")));
    }
  // Nothing stored: a later run with a budget solves afresh.
  EXPECT_TRUE(!fs::exists(cache) || fs::is_empty(cache));
}

TEST(ReferenceStage, ABudgetOfZeroOrLessIsAScenarioError) {
  const fs::path folder = fresh_folder();
  for (const char* budget : {"0", "-5.0", "2e6"}) {
    const fs::path scenario = folder / "bad.toml";
    write_text(scenario, std::string(kTinyScenario) + "[reference]\nbudget_s = " + budget + "\n");
    const auto result = run(scenario, folder / "out", folder / "cache");
    EXPECT_EQ(result.exit_code, kExitBadScenario) << budget << ": " << result.err;
    EXPECT_THAT(result.err, HasSubstr("budget_s")) << budget;
    EXPECT_THAT(result.err, HasSubstr("(0, 1e6] seconds")) << budget;
  }
}

}  // namespace
}  // namespace ccm::reports
