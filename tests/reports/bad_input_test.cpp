// Every input path of the command line refuses bad input with its own exit code and a message
// naming the file (or option) and the problem: mesh and rig files, scenario files, report
// folders given to compare / baseline update, and the command line itself. Bad files are
// generated here, in the test's folder.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>  // getpid: one shared report per test process

#include <ccm/io/rig_export.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using ::testing::AllOf;
using testing::ccm_suite;
using testing::CommandResult;
using testing::fresh_folder;
using ::testing::HasSubstr;
using testing::read_text;
using testing::write_text;
namespace fs = std::filesystem;

// The file's folder is the test's own; the message must name the file itself.
fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path path = fresh_folder() / name;
  write_text(path, text);
  return path;
}

// `run --rig FILE`: the command line's way in for a mesh or rig file.
CommandResult run_on_rig(const fs::path& file) {
  return ccm_suite({"--quiet", "run", "--rig", file.string(), "--out",
                    (file.parent_path() / "out").string(), "--no-images"});
}

const char* const kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";

// --- mesh files (read through Assimp by `run --rig`) -------------------------------------

TEST(BadMesh, NanCoordinate) {
  const fs::path file =
      write_file("nan.obj", std::string("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"));
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, AllOf(HasSubstr(file.string() + ": line 2: vertex 2 has a non-finite "
                                                          "coordinate 'nan'")));
}

TEST(BadMesh, InfiniteCoordinate) {
  const fs::path file = write_file("inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n");
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr(file.string() + ": line 5: '-inf' is not a finite number"));
}

TEST(BadMesh, FaceIndexOutOfRange) {
  const fs::path file = write_file("index.obj", std::string(kTriangleObj) + "f 1 2 9\n");
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr(file.string() + ": line 5: face refers to vertex 9 but only 4 "
                                                    "vertices are defined before it"));
}

TEST(BadMesh, FaceWithTwoVertices) {
  const fs::path file = write_file("short.obj", std::string(kTriangleObj) + "f 1 2\n");
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr(file.string() + ": line 5: a face needs at least 3 vertices"));
}

TEST(BadMesh, OnlyZeroAreaFacesLeaveNoTriangle) {
  // Collinear corners: no normal, no angles. Dropped; with nothing left, refused.
  const fs::path file =
      write_file("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n");
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr(file.string() + ": no triangle is left"));
}

TEST(BadMesh, NonManifoldEdge) {
  // Three triangles on the edge 0-1: the ARAP reference every run needs cannot take it.
  const fs::path file = write_file(
      "fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr(file.string() + ": non-manifold edge between vertices 0 and "
                                                    "1: 3 triangles share it"));
}

TEST(BadMesh, EmptyMesh) {
  const fs::path file = write_file("empty.obj", "# nothing but a comment\n");
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr(file.string() + ": "));
}

TEST(BadMesh, HugeDeclaredVertexCountInATinyOff) {
  // 2^31 vertices declared in a 60-byte file: refused before any reader allocates for them.
  const fs::path file =
      write_file("huge.off", "OFF\n2147483648 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err,
              AllOf(HasSubstr(file.string() + ": the header declares 2147483648 vertices"),
                    HasSubstr("truncated or corrupt")));
}

TEST(BadMesh, HugeDeclaredFaceCountInATinyPly) {
  const fs::path file = write_file(
      "huge.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\nelement face 4000000000\nproperty list uchar int vertex_indices\n"
      "end_header\n" +
          std::string(36, '\0'));
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, AllOf(HasSubstr(file.string() + ": the header declares 3 vertex, "
                                                          "4000000000 face elements"),
                                HasSubstr("truncated or corrupt")));
}

TEST(BadMesh, TruncatedBinaryStl) {
  std::string stl(80, ' ');
  const std::uint32_t triangles = 12;
  stl.append(reinterpret_cast<const char*>(&triangles), 4);  // little-endian on x86-64
  stl.append(50 * 3, '\0');                                  // 3 of the 12 triangles
  const fs::path file = write_file("cut.stl", stl);
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, AllOf(HasSubstr(file.string() + ": the header declares 12 triangles"),
                                HasSubstr("truncated or corrupt")));
}

TEST(BadMesh, StaticMeshHasNoJointForPsdAndCcm) {
  // A valid mesh without a skeleton: LBS and DQS run it (bind pose), PSD and CCM cannot.
  const fs::path file =
      write_file("static.obj", std::string(kTriangleObj) + "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n");
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr("the rig has no joint"));
  EXPECT_THAT(result.err, HasSubstr("--methods lbs,dqs"));
  const auto lbs = ccm_suite({"--quiet", "run", "--rig", file.string(), "--methods", "lbs,dqs",
                              "--out", (file.parent_path() / "lbs").string(), "--no-images"});
  EXPECT_EQ(lbs.exit_code, kExitSuccess) << lbs.err;
}

TEST(BadMesh, DeformAndValidateRefuseTheSameFile) {
  const fs::path file = write_file("nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  for (const char* command : {"deform", "validate"}) {
    std::vector<std::string> args{command, "--rig", file.string()};
    if (std::string(command) == "deform")
      args.insert(args.end(), {"--out", (file.parent_path() / "o.ply").string()});
    const auto result = ccm_suite(args);
    EXPECT_EQ(result.exit_code, kExitBadInput) << command;
    EXPECT_THAT(result.err, HasSubstr(file.string() + ": line 2: vertex 2 has a non-finite"))
        << command;
  }
}

// --- rig files (Assimp) -------------------------------------------------------------------

TEST(BadRig, GarbageFile) {
  const fs::path file = write_file("noise.glb", std::string("glTF\x02\0\0\0garbage", 15));
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr(file.string() + ": Assimp cannot read it"));
}

TEST(BadRig, TruncatedGltf) {
  const fs::path folder = fresh_folder();
  CylinderParams params;
  params.rings = 8;
  params.segments = 8;
  const fs::path whole = folder / "tube.gltf";
  export_rig_scene(whole, make_cylinder_scene(params), Overwrite::kNo);
  const std::string text = read_text(whole);
  const fs::path cut = folder / "cut.gltf";
  write_text(cut, text.substr(0, text.size() / 2));
  const auto result = run_on_rig(cut);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr(cut.string() + ": Assimp cannot read it"));
}

TEST(BadRig, HugeAccessorCountInAGltf) {
  // The first accessor (positions) claims 2^31 - 1 elements of a 6 KB buffer.
  const fs::path folder = fresh_folder();
  CylinderParams params;
  params.rings = 8;
  params.segments = 8;
  const fs::path file = folder / "tube.gltf";
  export_rig_scene(file, make_cylinder_scene(params), Overwrite::kNo);
  nlohmann::json gltf = nlohmann::json::parse(read_text(file));
  gltf["accessors"][0]["count"] = 2147483647;
  write_text(file, gltf.dump());
  const auto result = run_on_rig(file);
  EXPECT_EQ(result.exit_code, kExitBadInput);
  // Refused by the glTF check before Assimp reads it (kernel/io/src/gltf_file_check.cpp).
  EXPECT_THAT(result.err,
              AllOf(HasSubstr(file.string() + ": accessors[0]: 2147483647 elements of 12 bytes"),
                    HasSubstr("overrun bufferViews[0]")));
}

TEST(BadRig, MissingFileInAScenario) {
  const fs::path scenario = write_file(
      "ghost.toml", "[[scene]]\nkind = \"rig\"\nname = \"ghost\"\npath = \"no_such_rig.glb\"\n");
  const auto result = ccm_suite({"--quiet", "run", "--scenario", scenario.string(), "--out",
                                 (scenario.parent_path() / "out").string()});
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr("no_such_rig.glb: no such file"));
}

TEST(BadRig, MissingFileOnTheCommandLine) {
  const auto result = ccm_suite({"run", "--rig", "/nonexistent/rig.glb"});
  EXPECT_EQ(result.exit_code, kExitUsage);
  EXPECT_THAT(result.err, HasSubstr("/nonexistent/rig.glb"));
}

// --- scenario files -------------------------------------------------------------------------

CommandResult run_scenario(const std::string& name, const std::string& text) {
  const fs::path file = write_file(name, text);
  return ccm_suite({"--quiet", "run", "--scenario", file.string(), "--out",
                    (file.parent_path() / "out").string(), "--no-images"});
}

TEST(BadScenario, WrongType) {
  const auto result = run_scenario("type.toml", "[[scene]]\nkind = \"cylinder\"\nrings = \"64\"\n");
  EXPECT_EQ(result.exit_code, kExitBadScenario);
  EXPECT_THAT(result.err, HasSubstr("type.toml:3:9: key 'scene[0].rings': expected an integer, "
                                    "got a string"));
}

TEST(BadScenario, AbsurdResolutionIsRefusedBeforeAllocating) {
  // 10^9 rings: about 10^11 vertices. Refused while parsing, with the bytes it would need.
  const fs::path file =
      write_file("huge.toml", "[[scene]]\nkind = \"cylinder\"\nrings = 1000000000\n");
  const fs::path out = file.parent_path() / "out";
  const auto result =
      ccm_suite({"--quiet", "run", "--scenario", file.string(), "--out", out.string()});
  EXPECT_EQ(result.exit_code, kExitBadScenario);
  EXPECT_THAT(result.err,
              AllOf(HasSubstr("huge.toml:3:9: key 'scene[0].rings': 1000000000 rings x 48 "
                              "segments = 48000000002 vertices"),
                    HasSubstr("bytes), above the 8 GiB limit ([limits] max_run_gib raises it)")));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(file.parent_path() / "out.failed"));
}

TEST(BadScenario, MemoryLimitIsTheScenariosToRaise) {
  // 2000 x 1000 is about 2M vertices, some 20 GiB: refused by default, accepted when the
  // scenario says it means it (parsed only here, not run).
  const std::string scene = "[[scene]]\nkind = \"cylinder\"\nrings = 2000\nsegments = 1000\n";
  EXPECT_THROW(parse_scenario(scene, "big.toml"), ScenarioError);
  const Scenario raised = parse_scenario(scene + "[limits]\nmax_run_gib = 64\n", "big.toml");
  EXPECT_EQ(raised.scenes.front().rings, 2000);
  try {
    parse_scenario(scene + "[limits]\nmax_run_gib = 0\n", "big.toml");
    ADD_FAILURE() << "max_run_gib = 0 accepted";
  } catch (const ScenarioError& error) {
    EXPECT_THAT(error.what(), HasSubstr("big.toml:6:15: key 'limits.max_run_gib': must lie in "
                                        "(0, 1024]"));
  }
}

TEST(BadScenario, ZeroAndNegativeCounts) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"segments = 0", "key 'scene[0].segments': must be >= 4"},
      {"segments = 3", "key 'scene[0].segments': must be >= 4"},
      {"rings = -8", "key 'scene[0].rings': must be an even number >= 4"},
      {"bend = { step_deg = 0.0 }", "key 'scene[0].bend.step_deg': must be > 0"},
      {"bend = { step_deg = -10.0 }", "key 'scene[0].bend.step_deg': must be > 0"},
  };
  for (const auto& [line, message] : cases) {
    const auto result =
        run_scenario("counts.toml", "[[scene]]\nkind = \"cylinder\"\n" + line + "\n");
    EXPECT_EQ(result.exit_code, kExitBadScenario) << line;
    EXPECT_THAT(result.err, AllOf(HasSubstr("counts.toml:3:"), HasSubstr(message))) << line;
  }
  const auto images = run_scenario(
      "images.toml", "[[scene]]\nkind = \"cylinder\"\n[images]\nwidth = 0\nheight = 64\n");
  EXPECT_EQ(images.exit_code, kExitBadScenario);
  EXPECT_THAT(images.err, HasSubstr("images.toml:4:9: key 'images.width': must lie in [8, 8192]"));
}

TEST(BadScenario, ListsThatWouldMultiplyTheWork) {
  // A repeated view or animation renders or runs everything again; a million PSD samples is
  // a million ARAP solves and a dense 10^6 x 10^6 system.
  std::string samples = "sample_bends_deg = [";
  for (int k = 1; k <= 65; ++k) samples += fmt::format("{}{}", k > 1 ? ", " : "", k);
  samples += "]";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"[[scene]]\nkind = \"cylinder\"\n[images]\nviews = [\"side\", \"side\"]\n",
       ":4:9: key 'images.views': 'side' is listed twice"},
      {"[[scene]]\nkind = \"arm\"\nanimations = [\"bend\", \"twist\", \"bend\"]\n",
       ":3:14: key 'scene[0].animations': 'bend' is listed twice"},
      {"[[scene]]\nkind = \"cylinder\"\n[psd]\n" + samples + "\n",
       ":4:20: key 'psd.sample_bends_deg': 65 samples, more than 64"},
  };
  for (const auto& [text, message] : cases) {
    const auto result = run_scenario("lists.toml", text);
    EXPECT_EQ(result.exit_code, kExitBadScenario) << text;
    EXPECT_THAT(result.err, HasSubstr("lists.toml" + message)) << text;
  }
}

TEST(BadScenario, MalformedToml) {
  const auto result = run_scenario("syntax.toml", "[[scene]\nkind = \"cylinder\"\n");
  EXPECT_EQ(result.exit_code, kExitBadScenario);
  EXPECT_THAT(result.err, HasSubstr("syntax.toml:1:"));
}

TEST(BadBenchFile, FieldOfTheWrongKind) {
  // Valid JSON, but "run_type" is a number: this was an internal error (exit 7).
  const fs::path file = write_file(
      "bench.json", "{\"benchmarks\": [{\"name\": \"lbs/vertices:1000\", \"run_type\": 3}]}");
  const auto result =
      ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(), "--bench",
                 file.string(), "--out", (file.parent_path() / "out").string(), "--no-images"});
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr(file.string() + ": not Google Benchmark JSON"));
}

TEST(BadBenchFile, MalformedJson) {
  const fs::path file = write_file("bench.json", "{ \"benchmarks\": [ ");
  const auto result =
      ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(), "--bench",
                 file.string(), "--out", (file.parent_path() / "out").string(), "--no-images"});
  EXPECT_EQ(result.exit_code, kExitBadInput);
  EXPECT_THAT(result.err, HasSubstr(file.string() + ": not valid JSON"));
}

// --- report folders given to compare and baseline update ----------------------------------

class BadReport : public ::testing::Test {
 protected:
  // One small complete report, shared by the tests of this suite (a run takes a second).
  // One folder per process: ctest -j runs each test in its own process, and a shared folder
  // was removed by one test's set-up while another copied it (the loser then failed in
  // SetUpTestSuite, which ctest reports as "Skipped", so the test silently did not run).
  static void SetUpTestSuite() {
    good_ = fs::path(CCM_BINARY_DIR) / "reports-tests" /
            ("BadReport.good." + std::to_string(::getpid()));
    fs::remove_all(good_);
    const auto result =
        ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(), "--out",
                   good_.string(), "--scenes", "cylinder", "--methods", "lbs"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
  }
  static void TearDownTestSuite() { fs::remove_all(good_); }

  // A copy of the good report with report.json replaced by `text`.
  static fs::path with_report_json(const std::string& text) {
    const fs::path copy = fresh_folder() / "current";
    fs::copy(good_, copy, fs::copy_options::recursive);
    write_text(copy / "report.json", text);
    return copy;
  }

  // compare and baseline update both refuse `current`, naming `what` in the message.
  static void expect_refused(const fs::path& current, const std::string& what) {
    const auto compare = ccm_suite({"compare", good_.string(), current.string()});
    EXPECT_EQ(compare.exit_code, kExitBadReport) << compare.err;
    EXPECT_THAT(compare.err, AllOf(HasSubstr("ccm-suite compare: "), HasSubstr(what)));
    const fs::path baseline = current.parent_path() / "baseline";
    const auto update = ccm_suite({"baseline", "update", current.string(), baseline.string()});
    EXPECT_EQ(update.exit_code, kExitBadReport) << update.err;
    EXPECT_THAT(update.err, HasSubstr(what));
    EXPECT_FALSE(fs::exists(baseline));
  }

  static fs::path good_;
};
fs::path BadReport::good_;

TEST_F(BadReport, MissingFolder) {
  expect_refused(fresh_folder() / "nowhere", "nowhere: not a report folder (no such directory)");
}

TEST_F(BadReport, NotAFolder) {
  const fs::path file = fresh_folder() / "report.json";
  write_text(file, read_text(good_ / "report.json"));
  expect_refused(file, file.string() + ": not a report folder");
}

TEST_F(BadReport, TruncatedReportJson) {
  const std::string text = read_text(good_ / "report.json");
  const fs::path current = with_report_json(text.substr(0, text.size() / 3));
  expect_refused(current, (current / "report.json").string() + ": malformed JSON");
}

TEST_F(BadReport, MalformedReportJson) {
  nlohmann::json json = nlohmann::json::parse(read_text(good_ / "report.json"));
  json["runs"] = "not an array";
  const fs::path current = with_report_json(json.dump());
  expect_refused(current, (current / "report.json").string() + ":");
}

TEST_F(BadReport, NumberThatOverflowsADouble) {
  // Valid JSON syntax, but no double holds it: this was an internal error (exit 7).
  std::string text = read_text(good_ / "report.json");
  const std::string key = "\"volume_ratio\": ";
  const std::size_t at = text.find(key) + key.size();
  ASSERT_NE(at, std::string::npos + key.size());
  text.replace(at, text.find_first_of(",\n}", at) - at, "1e999");
  const fs::path current = with_report_json(text);
  expect_refused(current, (current / "report.json").string() + ": malformed JSON");
}

TEST_F(BadReport, AnotherSchemaVersion) {
  nlohmann::json json = nlohmann::json::parse(read_text(good_ / "report.json"));
  json["schema_version"] = json["schema_version"].get<int>() + 1;
  const fs::path current = with_report_json(json.dump());
  expect_refused(current, "is not the supported version");
}

TEST_F(BadReport, FailedRun) {
  nlohmann::json json = nlohmann::json::parse(read_text(good_ / "report.json"));
  json["status"] = "failed";
  json["error"] = "the test says so";
  const fs::path current = with_report_json(json.dump());
  expect_refused(current, "the run failed (the test says so)");
}

TEST_F(BadReport, CorruptOrMissingImage) {
  const fs::path current = with_report_json(read_text(good_ / "report.json"));
  const fs::path image = current / "images/cylinder/bend/lbs/side_001.png";
  ASSERT_TRUE(fs::exists(image));
  write_text(image, read_text(image).substr(0, 100));
  auto result = ccm_suite({"compare", good_.string(), current.string()});
  EXPECT_EQ(result.exit_code, kExitBadReport);
  EXPECT_THAT(result.err, AllOf(HasSubstr(image.string() + ": cannot read image"),
                                HasSubstr("the folder is incomplete or corrupt")));
  fs::remove(image);
  result = ccm_suite({"compare", good_.string(), current.string()});
  EXPECT_EQ(result.exit_code, kExitBadReport);
  EXPECT_THAT(result.err, HasSubstr("side_001.png"));
}

TEST_F(BadReport, BadTolerancesFileIsAScenarioError) {
  const fs::path file = fresh_folder() / "tol.toml";
  write_text(file, "[tolerances.volume_ratio]\nabs = \"big\"\n");
  const auto result =
      ccm_suite({"compare", good_.string(), good_.string(), "--tolerances", file.string()});
  EXPECT_EQ(result.exit_code, kExitBadScenario);
  EXPECT_THAT(result.err, HasSubstr(file.string() + ":2:7: key 'tolerances.volume_ratio.abs': "
                                                    "expected a number, got a string"));
}

TEST_F(BadReport, MissingReportJson) {
  const fs::path current = with_report_json("");
  fs::remove(current / "report.json");
  expect_refused(current, "report.json: missing");
}

// --- the command line ---------------------------------------------------------------------

TEST(BadCommandLine, UnknownOptionMissingArgumentAndBadValues) {
  const std::vector<std::vector<std::string>> lines{
      {"run", "--no-such-option"},
      {"compare", "only-one-folder"},
      {"frobnicate"},
      {},
      {"--threads", "-3", "run"},
      {"render", "--size", "3", "--out", "x.png"},
      {"validate", "--method", "xyz"},
      {"validate", "--frame", "two"},
  };
  for (const auto& line : lines) {
    const auto result = ccm_suite(line);
    EXPECT_EQ(result.exit_code, kExitUsage) << ::testing::PrintToString(line) << result.err;
    EXPECT_FALSE(result.err.empty()) << ::testing::PrintToString(line);
  }
}

TEST(BadCommandLine, ValuesThatNameNothing) {
  const std::string smoke = testing::smoke_scenario().string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"validate", "--scenario", smoke, "--frame", "99"},
       "--frame: 99 is outside 0..2 of cylinder/bend"},
      {{"validate", "--scenario", smoke, "--scene", "arm", "--animation", "wave"},
       "--animation: scene 'arm' has no animation 'wave'"},
      {{"validate", "--scenario", smoke, "--scene", "leg"}, "--scene: no scene named 'leg'"},
      {{"render", "--scenario", smoke, "--view", "bottom", "--out", "x.png"},
       "--view: view \"bottom\": unknown (expected side, front, top or three-quarter)"},
  };
  for (const auto& [line, message] : cases) {
    const auto result = ccm_suite(line);
    EXPECT_EQ(result.exit_code, kExitUsage) << message;
    EXPECT_THAT(result.err, HasSubstr(message));
  }
}

}  // namespace
}  // namespace ccm::reports
