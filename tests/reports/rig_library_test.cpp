// A rig library in a scenario (`kind = "rig_library"`): every rig of a folder or list file is
// its own scene, a rig with its own entry replaces the library's, and a rig that cannot be
// read is a failed scene with its reason while the others run (also through shards).
#include <gtest/gtest.h>

#include <ccm/io/rig_export.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/reports/rig_library.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <nlohmann/json.hpp>
#include <set>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::ccm_suite;
using testing::fresh_folder;
using testing::read_text;
using testing::write_text;
namespace fs = std::filesystem;

void export_tube(const fs::path& file, int rings) {
  CylinderParams params;
  params.rings = rings;
  params.segments = 8;
  params.bend_last_deg = 90.0;
  params.bend_step_deg = 45.0;
  fs::create_directories(file.parent_path());
  export_rig_scene(file, make_cylinder_scene(params), Overwrite::kNo);
}

const std::string kSettings = "[reference]\ncell_size = 0.5\n[images]\nwidth = 32\nheight = 32\n";

TEST(RigLibrary, EveryRigOfAFolderIsASceneAndABrokenOneFailsAlone) {
  const fs::path folder = fresh_folder();
  export_tube(folder / "lib/tube_b.gltf", 12);
  export_tube(folder / "lib/tube_a.gltf", 8);
  write_text(folder / "lib/broken.gltf", "{ this is not glTF");
  write_text(folder / "lib/notes.txt", "not a rig format: not listed");
  write_text(folder / "library.toml",
             "methods = [\"lbs\", \"dqs\"]\n"
             "[[scene]]\nkind = \"rig_library\"\nfolder = \"lib\"\nprefix = \"lib_\"\n"
             "[[scene]]\nkind = \"rig\"\nname = \"lib_tube_b\"\npath = \"lib/tube_b.gltf\"\n"
             "scale = 2.0\n" +
                 kSettings);
  const std::string scenario = (folder / "library.toml").string();
  const auto run =
      ccm_suite({"--quiet", "run", "--scenario", scenario, "--out", (folder / "report").string()});
  EXPECT_EQ(run.exit_code, kExitFramesFailed) << run.err;
  EXPECT_NE(run.err.find("FAILED scene lib_broken"), std::string::npos) << run.err;
  const Report report = read_report_folder(folder / "report");
  ASSERT_EQ(report.failed_scenes.size(), 1u);
  EXPECT_EQ(report.failed_scenes[0].scene, "lib_broken");
  EXPECT_NE(report.failed_scenes[0].reason.find("broken.gltf"), std::string::npos)
      << report.failed_scenes[0].reason;
  // In name order, where the library was written; tube_b once (its own entry, scale 2).
  std::vector<std::string> scenes;
  for (const RunRecord& r : report.runs)
    if (scenes.empty() || scenes.back() != r.scene) scenes.push_back(r.scene);
  EXPECT_EQ(scenes, (std::vector<std::string>{"lib_tube_a", "lib_tube_b"}));
  EXPECT_EQ(report.runs.size(), 4u);
  EXPECT_NE(read_text(folder / "report/index.html").find("FAILED scene"), std::string::npos);
  EXPECT_NE(read_text(folder / "report/junit.xml").find("failed scenes"), std::string::npos);

  // Sharded: every shard knows the failed scene, the merge keeps it once.
  for (const char* k : {"1/2", "2/2"})
    ccm_suite({"--quiet", "run", "--scenario", scenario, "--shard", k, "--no-images", "--out",
               (folder / (std::string("part") + k[0])).string()});
  const auto merge = ccm_suite({"merge", (folder / "part1").string(), (folder / "part2").string(),
                                "--out", (folder / "merged").string()});
  EXPECT_EQ(merge.exit_code, kExitFramesFailed) << merge.err;
  const Report merged = read_report_folder(folder / "merged");
  ASSERT_EQ(merged.failed_scenes.size(), 1u);
  EXPECT_EQ(merged.runs.size(), 4u);
}

TEST(RigLibrary, AListFileNamesRigsRelativeToItself) {
  const fs::path folder = fresh_folder();
  export_tube(folder / "rigs/tube.gltf", 8);
  write_text(folder / "rigs/list.txt", "# the nightly's rigs\n\n  tube.gltf  \ngone.glb\n");
  EXPECT_EQ(read_rig_list(folder / "rigs/list.txt"),
            (std::vector<fs::path>{folder / "rigs/tube.gltf", folder / "rigs/gone.glb"}));
  write_text(folder / "list.toml",
             "methods = [\"lbs\"]\n[[scene]]\nkind = \"rig_library\"\nlist = \"rigs/list.txt\"\n" +
                 kSettings);
  const auto run = ccm_suite({"--quiet", "run", "--scenario", (folder / "list.toml").string(),
                              "--no-images", "--out", (folder / "report").string()});
  EXPECT_EQ(run.exit_code, kExitFramesFailed) << run.err;
  const Report report = read_report_folder(folder / "report");
  ASSERT_EQ(report.runs.size(), 1u);
  EXPECT_EQ(report.runs[0].scene, "tube");
  ASSERT_EQ(report.failed_scenes.size(), 1u);
  EXPECT_EQ(report.failed_scenes[0].scene, "gone");
}

TEST(RigLibrary, BadLibraryEntriesAreScenarioErrors) {
  const fs::path folder = fresh_folder();
  fs::create_directories(folder / "empty");
  const auto check = [&](const std::string& entry, const std::string& expected) {
    write_text(folder / "bad.toml", "[[scene]]\nkind = \"rig_library\"\n" + entry);
    const auto run = ccm_suite(
        {"run", "--scenario", (folder / "bad.toml").string(), "--out", (folder / "out").string()});
    EXPECT_EQ(run.exit_code, kExitBadScenario) << entry;
    EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
  };
  check("folder = \"empty\"\n", "no rig file in the folder");
  check("folder = \"empty\"\nlist = \"x.txt\"\n", "exactly one of 'folder' and 'list'");
  check("list = \"nowhere.txt\"\n", "nowhere.txt: cannot read the rig list");
  check("folder = \"empty\"\nname = \"x\"\n", "name");
  EXPECT_FALSE(fs::exists(folder / "out"));
  // Clashing stems keep their extensions.
  EXPECT_EQ(rig_scene_names({"a/x.glb", "a/x.fbx", "a/y.dae"}, "p_"),
            (std::vector<std::string>{"p_x.glb", "p_x.fbx", "p_y"}));
}

TEST(ExportRig, WritesAScenesRigThatImportsAndKeepsWhatExists) {
  const fs::path folder = fresh_folder();
  const fs::path rig = folder / "tube.glb";
  const std::string scenario = testing::smoke_scenario().string();
  const auto first = ccm_suite({"--quiet", "export-rig", "--scenario", scenario, "--scene",
                                "cylinder", "--out", rig.string()});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  write_text(folder / "rig.toml",
             "methods = [\"lbs\"]\n[[scene]]\nkind = \"rig\"\npath = "
             "\"tube.glb\"\n" +
                 kSettings);
  const auto run = ccm_suite({"--quiet", "run", "--scenario", (folder / "rig.toml").string(),
                              "--no-images", "--out", (folder / "report").string()});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const auto again = ccm_suite({"export-rig", "--scenario", scenario, "--out", rig.string()});
  EXPECT_EQ(again.exit_code, kExitBadInput) << again.err;
  EXPECT_NE(again.err.find(rig.string()), std::string::npos) << again.err;
  const auto none =
      ccm_suite({"export-rig", "--scene", "nope", "--out", (folder / "x.gltf").string()});
  EXPECT_EQ(none.exit_code, kExitUsage);
  EXPECT_FALSE(fs::exists(folder / "x.gltf"));
}

}  // namespace
}  // namespace ccm::reports
