// Scenario files: the built-in default matches the issue, and bad input names file, line, key.
#include <gtest/gtest.h>

#include <algorithm>
#include <ccm/reports/scenario.hpp>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::fresh_folder;
using testing::read_text;
using testing::write_text;

TEST(Scenario, BuiltInDefaultIsTheShippedFile) {
  const std::string shipped =
      read_text(std::filesystem::path(CCM_SOURCE_DIR) / "scenarios/default.toml");
  EXPECT_EQ(std::string(default_scenario_text()), shipped);
  const auto printed = testing::ccm_suite({"run", "--print-default"});
  EXPECT_EQ(printed.exit_code, 0);
  EXPECT_EQ(printed.out, shipped);
}

TEST(Scenario, DefaultCoversBothScenesAllMethodsAndTheSweeps) {
  const Scenario scenario = default_scenario();
  // The paper's three and DQS, then CCM's ablations (issue 15), the Fig. 3 bulge run, and
  // CoR and DDM (issue 28).
  EXPECT_EQ(scenario.methods, (std::vector<std::string>{"lbs", "dqs", "psd", "ccm", "ccm_no_sample",
                                                        "ccm_no_free_joint", "ccm_world",
                                                        "ccm_bulge", "cor", "ddm"}));
  ASSERT_EQ(scenario.scenes.size(), 2u);
  EXPECT_EQ(scenario.scenes[0].kind, SceneKind::kCylinder);
  EXPECT_EQ(scenario.scenes[1].kind, SceneKind::kArm);
  for (const SceneSpec& scene : scenario.scenes) {
    EXPECT_DOUBLE_EQ(scene.bend.first_deg, 0.0);
    EXPECT_DOUBLE_EQ(scene.bend.last_deg, 150.0);
    EXPECT_DOUBLE_EQ(scene.bend.step_deg, 10.0);
  }
  EXPECT_EQ(scenario.scenes[1].animations, (std::vector<std::string>{"bend", "twist"}));
  EXPECT_DOUBLE_EQ(scenario.scenes[1].twist.last_deg, 180.0);
  EXPECT_DOUBLE_EQ(scenario.scenes[1].twist.step_deg, 15.0);
  EXPECT_EQ(scenario.images.width, 512);
  EXPECT_EQ(scenario.images.height, 512);
  EXPECT_DOUBLE_EQ(scenario.ccm.tension, -0.5);
  EXPECT_EQ(scenario.samples.source, "reference");
  EXPECT_EQ(scenario.reference.kind, "elastic");
  EXPECT_DOUBLE_EQ(scenario.ccm.alpha, 1.0);
  // The paper's Fig. 2 comparison is without bulging; the CCM layout keys (issue 15).
  EXPECT_DOUBLE_EQ(scenario.ccm.bulge_amplitude, 0.0);
  EXPECT_DOUBLE_EQ(scenario.ccm.fig3_bulge_amplitude, 0.15);
  EXPECT_STREQ(to_string(scenario.ccm.spline_frame), "bone");
  EXPECT_STREQ(to_string(scenario.ccm.knot_rule), "rigid");
  EXPECT_DOUBLE_EQ(scenario.ccm.knot_min_weight, 0.99);
  EXPECT_EQ(scenario.ccm.ring_chain_reach, 6);
  EXPECT_DOUBLE_EQ(scenario.scenes[0].blend_half_width, 0.35);
  EXPECT_DOUBLE_EQ(scenario.scenes[1].blend_half_width, 0.3);
  EXPECT_EQ(scenario.tolerances.metrics.at("volume_ratio").better, Better::kCloserToOne);
  EXPECT_EQ(scenario.tolerances.metrics.at("self_intersections").better, Better::kLower);
}

// The shipped parameterisation comparison (docs/ccm.md) names the three knot
// parameterisations on the paper's world-space splines.
TEST(Scenario, ParameterisationComparisonIsShippedAndValid) {
  const Scenario scenario =
      load_scenario(std::filesystem::path(CCM_SOURCE_DIR) / "scenarios/parameterisation.toml");
  for (const char* method : {"ccm", "ccm_centripetal", "ccm_uniform"})
    EXPECT_NE(std::find(scenario.methods.begin(), scenario.methods.end(), method),
              scenario.methods.end())
        << method;
  EXPECT_STREQ(to_string(scenario.ccm.spline_frame), "world");
  EXPECT_DOUBLE_EQ(scenario.ccm.alpha, 1.0);
  EXPECT_DOUBLE_EQ(scenario.ccm.bulge_amplitude, 0.0);
}

// Writes `text` to a file and expects load_scenario to fail naming "file:line" and the key.
void expect_error(const std::string& text, int line, const std::string& key,
                  const std::string& problem) {
  const std::filesystem::path path = fresh_folder() / "bad.toml";
  write_text(path, text);
  try {
    load_scenario(path);
    FAIL() << "no error for:\n" << text;
  } catch (const ScenarioError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(path.string() + ":" + std::to_string(line) + ":"), std::string::npos)
        << message;
    EXPECT_NE(message.find("'" + key + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << message;
  }
}

constexpr const char* kScene = "[[scene]]\nkind = \"cylinder\"\n";

TEST(Scenario, UnknownKeyNamesFileLineAndKey) {
  expect_error(std::string(kScene) + "rings = 8\nringz = 8\n", 4, "scene[0].ringz", "unknown key");
  expect_error(std::string(kScene) + "[ccm]\ntension = 0.1\nbulge = 2\n", 5, "ccm.bulge",
               "unknown key");
  expect_error(std::string("colour = 1\n") + kScene, 1, "colour", "unknown key");
}

TEST(Scenario, WrongTypeNamesFileLineAndKey) {
  expect_error(std::string(kScene) + "rings = \"many\"\n", 3, "scene[0].rings",
               "expected an integer, got a string");
  expect_error(std::string(kScene) + "[images]\nwidth = 64.5\n", 4, "images.width",
               "expected an integer, got a float");
  expect_error(std::string("methods = \"lbs\"\n") + kScene, 1, "methods", "expected an array");
}

TEST(Scenario, ImpossibleValueNamesFileLineAndKey) {
  expect_error(std::string(kScene) + "[ccm]\ntension = 1.5\n", 4, "ccm.tension",
               "must lie in [-1, 1]");
  expect_error(std::string(kScene) + "[ccm]\ntangent_rule = \"catmull\"\n", 4, "ccm.tangent_rule",
               "must be \"non_uniform\" or \"paper\"");
  expect_error(std::string(kScene) + "[ccm]\nsample_blend = \"gaussian\"\n", 4, "ccm.sample_blend",
               "must be \"collapse\" or \"rbf\"");
  expect_error(std::string(kScene) + "[ccm]\nspline_frame = \"local\"\n", 4, "ccm.spline_frame",
               "must be \"bone\" or \"world\"");
  expect_error(std::string(kScene) + "[ccm]\nknot_rule = \"rings\"\n", 4, "ccm.knot_rule",
               "must be \"rigid\" or \"blend_rings\"");
  expect_error(std::string(kScene) + "[ccm]\nknot_min_weight = 0.4\n", 4, "ccm.knot_min_weight",
               "must lie in (0.5, 1]");
  expect_error(std::string(kScene) + "[ccm]\nring_chain_reach = -1\n", 4, "ccm.ring_chain_reach",
               "must be >= 0");
  expect_error(std::string(kScene) + "blend_half_width = -0.1\n", 3, "scene[0].blend_half_width",
               "must be >= 0");
  expect_error(std::string(kScene) + "[samples]\nsource = \"artist\"\n", 4, "samples.source",
               "must be \"dqs\" or \"reference\"");
  expect_error(
      std::string(kScene) + "bend = { first_deg = 0.0, last_deg = 90.0, step_deg = 0.0 }\n", 3,
      "scene[0].bend.step_deg", "must be > 0");
  expect_error(std::string(kScene) + "segments = 2\n", 3, "scene[0].segments", "must be >= 4");
  expect_error(std::string("methods = [\"lbs\", \"xyz\"]\n") + kScene, 1, "methods",
               "'xyz' is not a method");
  expect_error(std::string(kScene) + "[tolerances.volume_ratio]\nbetter = \"sideways\"\n", 4,
               "tolerances.volume_ratio.better", "is not one of");
}

TEST(Scenario, ReferenceKeysAreChecked) {
  expect_error(std::string(kScene) + "[reference]\nkind = \"arap\"\n", 4, "reference.kind",
               "must be \"elastic\", \"surface_arap\" or \"meshes\"");
  expect_error(std::string(kScene) + "[reference]\ncell_size = 0.01\n", 4, "reference.cell_size",
               "must lie in [0.05, 2]");
  expect_error(std::string(kScene) + "[reference]\ncore_radius = 0.6\n", 4, "reference.core_radius",
               "must lie in (0, 0.5]");
  expect_error(std::string(kScene) + "[reference]\npoisson_ratio = 0.5\n", 4,
               "reference.poisson_ratio", "must lie in [0, 0.495]");
  expect_error(std::string(kScene) + "[reference]\nmax_step_deg = 0.1\n", 4,
               "reference.max_step_deg", "must lie in [0.5, 90]");
  expect_error(std::string(kScene) + "[reference]\nmax_iterations = 0\n", 4,
               "reference.max_iterations", "must lie in [1, 1000]");
  expect_error(std::string(kScene) + "[reference]\nkind = \"meshes\"\n", 3, "reference.meshes",
               "needs one mesh file per frame");
  expect_error(std::string(kScene) + "[reference]\nmeshes = [\"a.obj\"]\n", 4, "reference.meshes",
               "only kind = \"meshes\" takes mesh files");
  expect_error(std::string(kScene) + "[reference]\nkind = \"elastic\"\nsize = 1\n", 5,
               "reference.size", "unknown key");
  // Two animations: the meshes could not be matched to frames.
  expect_error(std::string("[[scene]]\nkind = \"arm\"\n") +
                   "[reference]\nkind = \"meshes\"\nmeshes = [\"a.obj\"]\n",
               4, "reference.kind", "one scene and one animation");
}

TEST(Scenario, SyntaxErrorNamesFileAndLine) {
  const std::filesystem::path path = fresh_folder() / "broken.toml";
  write_text(path, "name = \"x\"\n[[scene]\n");
  try {
    load_scenario(path);
    FAIL();
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string() + ":2:"), std::string::npos)
        << error.what();
  }
}

TEST(Scenario, CommandLineReportsScenarioErrorsWithTheirExitCode) {
  const std::filesystem::path folder = fresh_folder();
  write_text(folder / "bad.toml", std::string(kScene) + "rings = 7\n");
  const auto result = testing::ccm_suite(
      {"run", "--scenario", (folder / "bad.toml").string(), "--out", (folder / "out").string()});
  EXPECT_EQ(result.exit_code, kExitBadScenario);
  EXPECT_NE(result.err.find("bad.toml:3:"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("scene[0].rings"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(folder / "out"));
}

}  // namespace
}  // namespace ccm::reports

namespace ccm::reports {
namespace {

TEST(Scenario, CorAndDdmSettingsAreReadAndRangeChecked) {
  const std::string kScene = "[[scene]]\nname = \"c\"\nkind = \"cylinder\"\n";
  const Scenario scenario = parse_scenario(
      "methods = [\"cor\", \"ddm\"]\n" + kScene +
          "[cor]\nsigma = 0.2\nsubdivision_threshold = 0.1\n"
          "[ddm]\np = 5\nlambda = 2.0\nkappa = 0.5\nalpha = 0.3\nomega_threshold = 1e-3\n",
      "t.toml");
  EXPECT_DOUBLE_EQ(scenario.cor.sigma, 0.2);
  EXPECT_DOUBLE_EQ(scenario.cor.subdivision_threshold, 0.1);
  EXPECT_EQ(scenario.ddm.iterations, 5);
  EXPECT_DOUBLE_EQ(scenario.ddm.lambda, 2.0);
  EXPECT_DOUBLE_EQ(scenario.ddm.kappa, 0.5);
  EXPECT_DOUBLE_EQ(scenario.ddm.alpha, 0.3);
  EXPECT_DOUBLE_EQ(scenario.ddm.omega_threshold, 1e-3);
  // Each bad value names its key.
  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {"[cor]\nsigma = 0.0\n", "cor.sigma"},
           {"[cor]\nsubdivision_threshold = -1.0\n", "cor.subdivision_threshold"},
           {"[ddm]\np = 0\n", "ddm.p"},
           {"[ddm]\nlambda = -1.0\n", "ddm.lambda"},
           {"[ddm]\nlambda = 1.0\nkappa = 2.0\n", "ddm.kappa"},
           {"[ddm]\nalpha = 1.0\n", "ddm.alpha"},
           {"[ddm]\nomega_threshold = 0.5\n", "ddm.omega_threshold"},
           {"[ddm]\nsmoothness = 1.0\n", "smoothness"}}) {
    try {
      parse_scenario(kScene + text, "t.toml");
      ADD_FAILURE() << text;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace ccm::reports
