// Inputs found by fuzz/fuzz_mesh_io.cpp and fuzz/fuzz_rig_import.cpp (docs/fuzzing.md), kept
// as regression tests: each must be refused with a MeshError naming the file and the
// problem. Before the fixes OpenMesh looped for ever, crashed or exhausted memory on them,
// so each read runs under a watchdog that fails the test (and ends the process: the read
// cannot be interrupted) instead of hanging the suite.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <ccm/core/errors.hpp>
#include <ccm/io/mesh_io.hpp>
#include <ccm/io/rig_export.hpp>
#include <ccm/io/rig_import.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

namespace ccm {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path write_input(const std::string& name, const std::string& bytes) {
  const fs::path dir =
      fs::temp_directory_path() / ("ccm-fuzz-regress-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The message read_mesh refused the file with ("accepted" if it did not).
std::string refusal(const std::string& name, const std::string& bytes) {
  const fs::path path = write_input(name, bytes);
  auto reading = std::async(std::launch::async, [path] {
    try {
      read_mesh(path);
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  });
  if (reading.wait_for(std::chrono::seconds(60)) != std::future_status::ready) {
    std::fprintf(stderr, "read_mesh(%s) did not return within 60 s (the OpenMesh hang)\n",
                 path.c_str());
    std::_Exit(1);
  }
  return reading.get();
}

const std::string kTriangleBody = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

TEST(FuzzRegression, PlyWithoutEndHeaderIsRefused) {
  // The fuzzer's input, reduced: OpenMesh read tokens for ever looking for end_header.
  EXPECT_THAT(refusal("a.ply", "ply\no ascii"), HasSubstr("a.ply: the header has no end_header"));
}

TEST(FuzzRegression, PlyWhoseFirstLineEndsInATabIsChecked) {
  // OpenMesh trims the first line, so "ply\t" is a PLY to it; the checks used to compare the
  // line exactly, skip this file, and leave OpenMesh to loop on its broken header.
  EXPECT_THAT(refusal("tab.ply", "ply\t\nformat ascii 1.0\nelement ve\nend_header\n0 0 0\n"),
              HasSubstr("tab.ply: line 3: 'element ve' is not 'element <name>"));
}

TEST(FuzzRegression, PlyFormatWithoutVersionIsRefused) {
  // ">> version" fails on "element", every later read fails and the header loop never ends.
  EXPECT_THAT(refusal("b.ply",
                      "ply\nformat ascii\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n" +
                          kTriangleBody),
              HasSubstr("b.ply: the PLY header does not start with 'format"));
}

TEST(FuzzRegression, PlyPropertyBeforeAnyElementIsRefused) {
  // OpenMesh appended the property to elements_.back() of an empty list: a SEGV.
  EXPECT_THAT(refusal("c.ply",
                      "ply\nformat ascii 1.0\nproperty float x\nelement vertex 0\n"
                      "end_header\n"),
              HasSubstr("c.ply: the PLY header has a property before any element"));
}

TEST(FuzzRegression, PlyListPropertyShortOfItsWordsIsRefused) {
  // "property list uchar" eats "end_header" as its name; the loop then reads the body as
  // keywords and never stops.
  EXPECT_THAT(refusal("d.ply",
                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty list uchar\n"
                      "end_header\n" +
                          kTriangleBody),
              HasSubstr("d.ply: the PLY header ends, or stops being readable, before its "
                        "end_header"));
  // The same through an unknown word: OpenMesh skips "foo" alone, then takes "property".
  EXPECT_THAT(refusal("e.ply",
                      "ply\nformat ascii 1.0\nelement vertex 3\nfoo property\n"
                      "end_header\n" +
                          kTriangleBody),
              HasSubstr("e.ply: the PLY header ends"));
}

TEST(FuzzRegression, PlyFaceCountThatOverflowsIsRefused) {
  // A face count past 32 bits reads as 4294967295 with failbit set; OpenMesh pushed that
  // many indices (16 GiB) whatever the stream said.
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_THAT(refusal("f.ply", header + "135355338454246521 0 1 2\n"),
              HasSubstr("f.ply: face 0 of 1, property 'vertex_indices': not a list value"));
  EXPECT_THAT(refusal("g.ply", header + "4000000000 0 1 2\n"),
              HasSubstr("g.ply: face 0 of 1 lists 4000000000 vertices, more than the file holds"));
  // A vertex coordinate that is not a number derails every read after it the same way.
  EXPECT_THAT(refusal("h.ply",
                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\n"
                      "property list uchar int vertex_indices\nend_header\n"
                      "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"),
              HasSubstr("h.ply: vertex 1 of 3, property 'y': not a float value"));
}

TEST(FuzzRegression, OffKeywordRunIntoOtherTextIsRefused) {
  // The fuzzer's input: OpenMesh took "OFFproperty" for an OFF keyword, failed to read the
  // counts and reserved 4.6 GB for an uninitialised one.
  EXPECT_THAT(refusal("run-on.off", "OFFproperty floaproperty list uchar int vertex_index47\n"),
              HasSubstr("run-on.off: line 1: 'OFFproperty' is not an OFF keyword"));
  // The keywords OpenMesh knows still read.
  for (const char* keyword : {"OFF", "COFF", "NOFF", "STOFF"}) {
    const std::string body = std::string(keyword) == "OFF"    ? ""
                             : std::string(keyword) == "COFF" ? " 255 255 255 255"
                             : std::string(keyword) == "NOFF" ? " 0 0 1"
                                                              : " 0 0";
    std::string text = std::string(keyword) + "\n3 1 0\n";
    for (const char* p : {"0 0 0", "1 0 0", "0 1 0"}) text += std::string(p) + body + "\n";
    text += "3 0 1 2\n";
    EXPECT_EQ(refusal(std::string("ok-") + keyword + ".off", text), "accepted") << keyword;
  }
}

// The checks must not refuse a well-formed file: the same triangle reads back.
TEST(FuzzRegression, WellFormedAsciiPlyStillReads) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar red\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n"
      "0 0 0 255\n1 0 0 0\n0 1 0 7\n3 0 1 2\n";
  const fs::path path = write_input("ok.ply", text);
  const Mesh mesh = read_mesh(path);
  EXPECT_EQ(mesh.vertex_count(), 3u);
  EXPECT_EQ(mesh.triangle_count(), 1u);
}

// A Collada file of the suite's own cylinder, as text, for the rig importer's cases.
std::string collada_text() {
  Scene scene = make_cylinder_scene({.rings = 4, .segments = 4});
  scene.animations.resize(1);
  const fs::path path = write_input("seed.dae", "");
  fs::remove(path);
  export_rig_scene(path, scene, Overwrite::kNo);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string fmt_accessor(std::size_t i) {
  return "accessors[" + std::to_string(i) + "]: ";
}

std::string rig_refusal(const std::string& name, const std::string& bytes) {
  const fs::path path = write_input(name, bytes);
  try {
    import_and_complete_rig(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(FuzzRegression, ColladaSeedImports) {
  EXPECT_EQ(rig_refusal("seed-copy.dae", collada_text()), "accepted");
}

TEST(FuzzRegression, ColladaIndexListWithANonNumberIsRefused) {
  // The fuzzer's input: one '%' in a <p> list ("27%21") made Assimp 5.2 ask for 2.4 GB.
  const std::string text = std::regex_replace(collada_text(), std::regex("<p>(\\d+) (\\d+)"),
                                              "<p>$1%$2", std::regex_constants::format_first_only);
  EXPECT_THAT(rig_refusal("percent.dae", text), HasSubstr("percent.dae: line "));
  EXPECT_THAT(rig_refusal("percent.dae", text), HasSubstr("<p> index list holds '"));
}

TEST(FuzzRegression, ColladaArrayCountPastItsValuesIsRefused) {
  // Assimp reserves what count="..." declares before reading: 900 million floats, 3.6 GB.
  std::string text = collada_text();
  const std::size_t count = text.find("count=\"", text.find("<float_array")) + 7;
  text = text.substr(0, count) + "900000000" + text.substr(text.find('"', count));
  EXPECT_THAT(rig_refusal("count.dae", text),
              HasSubstr("<float_array> declares 900000000 values but holds "));
}

TEST(FuzzRegression, ColladaAccessorPastItsArrayIsRefused) {
  // The fuzzer's input: an animation's time array declaring one value fewer than its
  // accessor reads; Assimp 5.2's ai_assert(pos < mValues.size()) aborted the process.
  std::string text = collada_text();
  const std::size_t array = text.find("-input-array\" count=\"");
  ASSERT_NE(array, std::string::npos);
  const std::size_t count = array + 21;
  text = text.substr(0, count) + "1" + text.substr(text.find('"', count));
  EXPECT_THAT(rig_refusal("accessor.dae", text), HasSubstr("-input-array' reads "));
  EXPECT_THAT(rig_refusal("accessor.dae", text), HasSubstr("but the array has 1"));
}

// The suite's own cylinder as a .gltf (its buffer in a .bin beside it), as JSON.
nlohmann::json gltf_json(const std::string& stem, fs::path& written) {
  Scene scene = make_cylinder_scene({.rings = 4, .segments = 4});
  written = write_input(stem + ".gltf", "");
  fs::remove(written);
  fs::remove(fs::path(written).replace_extension(".bin"));
  export_rig_scene(written, scene, Overwrite::kNo);
  std::ifstream in(written);
  return nlohmann::json::parse(in);
}

TEST(FuzzRegression, GltfAccessorPastItsBufferViewIsRefused) {
  // The fuzzer's input: an accessor moved one byte into its view ("byteOffset": 1), so that
  // its last element ends past it; Assimp 5.2 copied it out of bounds (heap overflow).
  fs::path path;
  nlohmann::json gltf = gltf_json("accessor", path);
  EXPECT_EQ(rig_refusal(path.filename().string(), gltf.dump()), "accepted");
  std::size_t chosen = 0;
  while (!gltf["accessors"][chosen].contains("bufferView")) ++chosen;
  gltf["accessors"][chosen]["byteOffset"] = 1;
  std::ofstream(path) << gltf.dump();
  try {
    import_and_complete_rig(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(fmt_accessor(chosen)));
    EXPECT_THAT(e.what(), HasSubstr("overrun bufferViews["));
  }
}

TEST(FuzzRegression, GltfBufferViewPastItsBufferIsRefused) {
  fs::path path;
  nlohmann::json gltf = gltf_json("view", path);
  gltf["bufferViews"][0]["byteLength"] = gltf["buffers"][0]["byteLength"].get<std::uint64_t>() + 1;
  std::ofstream(path) << gltf.dump();
  try {
    import_and_complete_rig(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bufferViews[0] covers bytes 0.."));
  }
}

TEST(FuzzRegression, GlbChunkLongerThanTheFileIsRefused) {
  // The fuzzer's input: a 7 KB .glb whose JSON chunk declares 3.3 GB, which Assimp allocated.
  Scene scene = make_cylinder_scene({.rings = 4, .segments = 4});
  const fs::path path = write_input("chunk.glb", "");
  fs::remove(path);
  export_rig_scene(path, scene, Overwrite::kNo);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string bytes = buffer.str();
  ASSERT_GT(bytes.size(), 20u);
  EXPECT_EQ(rig_refusal("chunk-ok.glb", bytes), "accepted");
  bytes[15] = static_cast<char>(0xc4);  // chunk 0's length, most significant byte
  EXPECT_THAT(rig_refusal("chunk.glb", bytes),
              HasSubstr("chunk.glb: a GLB chunk at byte 12 declares"));
  bytes[15] = 0;
  bytes += "padding";  // the header's total length no longer matches the file
  EXPECT_THAT(rig_refusal("total.glb", bytes), HasSubstr("total.glb: the GLB header declares"));
}

TEST(FuzzRegression, OffLineOfOnlyAVerticalTabIsSkipped) {
  // A line holding only "\v" counted as content but split into no token: check_off read
  // tokens.front() of an empty vector (UBSan: reference binding to null).
  EXPECT_THAT(refusal("vt.off", "\v\n"), HasSubstr("vt.off: "));
  EXPECT_EQ(refusal("vt-ok.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n\f\n0 1 0\n3 0 1 2\n"), "accepted");
}

TEST(FuzzRegression, ColladaVertexWeightsDisagreeingWithTheirListsAreRefused) {
  // The fuzzer's input: <vertex_weights count="09"> over the 18 vertices that <vcount>
  // lists; Assimp 5.2 then followed a pointer made of text (SEGV).
  std::string text = collada_text();
  const std::size_t at = text.find("<vertex_weights count=\"");
  ASSERT_NE(at, std::string::npos);
  const std::size_t count = at + 23;
  text = text.substr(0, count) + "09" + text.substr(text.find('"', count));
  EXPECT_THAT(rig_refusal("weights.dae", text),
              HasSubstr("<vertex_weights count=\"9\"> has 18 entries in <vcount>"));
}

}  // namespace
}  // namespace ccm

namespace ccm {
namespace {

// Found by fuzz_rig_import: a mutated ASCII FBX (made from the suite's own FBX seed) on which
// Assimp 5.2's FBX converter fails ai_assert(out_idx != nullptr) and aborts the process. The
// import runs in a child process, so the abort becomes an error naming the file.
TEST(FuzzRegression, FbxThatAbortsAssimpIsAnInputErrorNotACrash) {
  const std::filesystem::path file =
      std::filesystem::path(CCM_SOURCE_DIR) / "tests/kernel/data/fbx_converter_abort.fbx";
  ASSERT_TRUE(std::filesystem::exists(file));
  try {
    import_and_complete_rig(file);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("fbx_converter_abort.fbx"));
    EXPECT_THAT(error.what(), ::testing::HasSubstr("the importer died on this file: signal "));
  }
}

// Found by fuzz_rig_import (issue 32): a 12.9 KB malformed Collada file that the Collada
// guards let through; Assimp 5.2's Collada importer then corrupts the heap (glibc aborts with
// "munmap_chunk(): invalid pointer", signal 6; under ASan a SEGV inside libassimp). Nothing
// of ours can name the defect: the child process dies instead of the suite. Whether the
// corruption kills the child depends on the heap it inherits: as the first import of a
// process (ctest runs each test alone) it dies by a signal; after other imports in the same
// process Assimp may instead report "Unable to resolve library reference". Either is an
// InputError naming the file; the command-line tests (ImporterCrash.*) run the real program.
TEST(FuzzRegression, ColladaThatCrashesAssimpIsAnInputErrorNotACrash) {
  const std::filesystem::path file =
      std::filesystem::path(CCM_SOURCE_DIR) / "tests/kernel/data/collada_importer_abort.dae";
  ASSERT_TRUE(std::filesystem::exists(file));
  try {
    import_and_complete_rig(file);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_THAT(message, HasSubstr(file.string() + ": "));
    EXPECT_TRUE(message.find(": the importer died on this file: signal ") != std::string::npos ||
                message.find(": Assimp cannot read it") != std::string::npos)
        << message;
  }
}

}  // namespace
}  // namespace ccm
