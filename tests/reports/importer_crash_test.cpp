// A file that crashes Assimp (tests/kernel/data/collada_importer_abort.dae, found by
// fuzz_rig_import) costs one InputError, never the process: `deform --rig` and `run --rig`
// exit 3 with one line naming the file and the signal, and in a rig library that scene
// fails with its reason while the good rigs beside it run and the report is written. The
// real program runs (CCM_SUITE_BINARY): whether Assimp's heap corruption kills its child
// depends on the heap the child inherits, and a fresh program is what a user runs.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <ccm/io/rig_export.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cstdlib>

#include "report_test_support.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define CCM_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CCM_TEST_UNDER_ASAN 1
#endif
#endif

namespace ccm::reports {
namespace {

using testing::fresh_folder;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

const fs::path kCrashingFile =
    fs::path(CCM_SOURCE_DIR) / "tests/kernel/data/collada_importer_abort.dae";

// What every command says about the file: its name, then how the importer died.
const std::string kDied = kCrashingFile.string() + ": the importer died on this file: signal ";

// Under AddressSanitizer Assimp's heap corruption lands in ASan's allocator instead of
// glibc's and need not kill the child (the clang fuzz build reads on and reports "Unable to
// resolve library reference"); the child's stderr is not captured there either. So in a
// sanitizer build the message may be Assimp's own error, and only the file is required.
void expect_importer_verdict(const std::string& err) {
#ifdef CCM_TEST_UNDER_ASAN
  if (err.find(kDied) == std::string::npos) {
    EXPECT_THAT(err, HasSubstr(kCrashingFile.string() + ": Assimp cannot read it"));
    return;
  }
#endif
  EXPECT_THAT(err, HasSubstr(kDied));
}

std::size_t lines_of(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// The real ccm-suite with `args`, its stderr in `folder`/stderr.txt.
testing::CommandResult run_program(const fs::path& folder, const std::vector<std::string>& args) {
  // Formatted, not concatenated: GCC 12 warns (-Wrestrict, falsely) on " " + std::string.
  const fs::path err = folder / "stderr.txt";
  std::string command = fmt::format("'{}'", CCM_SUITE_BINARY);
  for (const std::string& arg : args) command += fmt::format(" '{}'", arg);
  command += fmt::format(" >/dev/null 2>'{}' </dev/null", err.string());
  const int status = std::system(command.c_str());
  testing::CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.err = testing::read_text(err);
  return result;
}

TEST(ImporterCrash, DeformRigExitsThreeWithOneLineNamingTheFileAndTheSignal) {
  const fs::path folder = fresh_folder();
  const auto result = run_program(folder, {"deform", "--rig", kCrashingFile.string(), "--method",
                                           "lbs", "--out", (folder / "x.obj").string()});
  EXPECT_EQ(result.exit_code, kExitBadInput) << result.err;
  expect_importer_verdict(result.err);
#ifndef CCM_TEST_UNDER_ASAN
  EXPECT_EQ(lines_of(result.err), 1u) << result.err;
#endif
  EXPECT_FALSE(fs::exists(folder / "x.obj"));
}

TEST(ImporterCrash, RunRigExitsThreeNamingTheFileAndTheSignal) {
  const fs::path folder = fresh_folder();
  const auto result = run_program(folder, {"--quiet", "run", "--rig", kCrashingFile.string(),
                                           "--out", (folder / "out").string(), "--no-images"});
  EXPECT_EQ(result.exit_code, kExitBadInput) << result.err;
  expect_importer_verdict(result.err);
}

TEST(ImporterCrash, InARigLibraryThatSceneFailsWithItsReasonAndTheOthersRun) {
  const fs::path folder = fresh_folder();
  for (int rings : {8, 10}) {
    CylinderParams params;
    params.rings = rings;
    params.segments = 8;
    params.bend_last_deg = 90.0;
    params.bend_step_deg = 45.0;
    export_rig_scene(folder / ("lib/tube_" + std::to_string(rings) + ".glb"),
                     make_cylinder_scene(params), Overwrite::kNo);
  }
  fs::copy_file(kCrashingFile, folder / "lib/crashing.dae");
  testing::write_text(folder / "library.toml",
                      "methods = [\"lbs\"]\n"
                      "[[scene]]\nkind = \"rig_library\"\nfolder = \"lib\"\n"
                      "[reference]\ncell_size = 0.5\n[images]\nwidth = 32\nheight = 32\n");
  const auto run =
      run_program(folder, {"--quiet", "run", "--scenario", (folder / "library.toml").string(),
                           "--out", (folder / "report").string()});
  EXPECT_EQ(run.exit_code, kExitFramesFailed) << run.err;
  const Report report = read_report_folder(folder / "report");
  ASSERT_EQ(report.failed_scenes.size(), 1u);
  EXPECT_EQ(report.failed_scenes[0].scene, "crashing");
#ifdef CCM_TEST_UNDER_ASAN
  EXPECT_THAT(report.failed_scenes[0].reason, HasSubstr("crashing.dae: "));
#else
  EXPECT_THAT(report.failed_scenes[0].reason,
              HasSubstr("crashing.dae: the importer died on this file: signal "));
#endif
  std::vector<std::string> scenes;
  for (const RunRecord& r : report.runs)
    if (scenes.empty() || scenes.back() != r.scene) scenes.push_back(r.scene);
  EXPECT_EQ(scenes, (std::vector<std::string>{"tube_10", "tube_8"}));
}

}  // namespace
}  // namespace ccm::reports
