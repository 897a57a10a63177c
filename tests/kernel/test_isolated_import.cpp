// The rig import runs Assimp in a forked child process (kernel/io/src/child_process_call.cpp)
// and gets the scene back as bytes (import_result_wire.cpp): the scene, its warnings and its
// errors must be exactly those of an import in this process, and a child that crashes, runs
// past its time or out of its memory must be an InputError naming the file.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ccm/core/errors.hpp>
#include <ccm/io/rig_export.hpp>
#include <ccm/io/rig_import.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#if defined(__SANITIZE_ADDRESS__)
#define CCM_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CCM_TEST_UNDER_ASAN 1
#endif
#endif

namespace ccm {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path scratch_folder(const std::string& test) {
  const fs::path dir =
      fs::temp_directory_path() / ("ccm-isolated-" + std::to_string(::getpid()) + "-" + test);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A real character from Debian's assimp-testmodels (installed by the test dependencies):
// 2,633 vertices after welding, with bones and a clip.
const fs::path kCharacter = "/usr/share/assimp/models/X/BCN_Epileptic.X";

RigImportOptions in_process() {
  RigImportOptions options;
  options.isolate = false;
  return options;
}

bool same_bits(const Affine& a, const Affine& b) {
  return std::memcmp(a.matrix().data(), b.matrix().data(), sizeof(double) * 16) == 0;
}

// Every field of the scene, bit for bit.
void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.rig.name, b.rig.name);
  ASSERT_EQ(a.rig.bind_mesh.positions.size(), b.rig.bind_mesh.positions.size());
  for (std::size_t v = 0; v < a.rig.bind_mesh.positions.size(); ++v)
    ASSERT_EQ(a.rig.bind_mesh.positions[v], b.rig.bind_mesh.positions[v]) << "vertex " << v;
  EXPECT_EQ(a.rig.bind_mesh.triangles, b.rig.bind_mesh.triangles);
  ASSERT_EQ(a.rig.skeleton.bone_count(), b.rig.skeleton.bone_count());
  for (std::size_t i = 0; i < a.rig.skeleton.bone_count(); ++i) {
    EXPECT_EQ(a.rig.skeleton.bone(i).name, b.rig.skeleton.bone(i).name);
    EXPECT_EQ(a.rig.skeleton.bone(i).parent, b.rig.skeleton.bone(i).parent);
    EXPECT_TRUE(same_bits(a.rig.skeleton.bone(i).local_bind, b.rig.skeleton.bone(i).local_bind));
    EXPECT_TRUE(same_bits(a.rig.skeleton.world_bind()[i], b.rig.skeleton.world_bind()[i]));
  }
  EXPECT_EQ(a.rig.weights.bone_count(), b.rig.weights.bone_count());
  EXPECT_EQ(a.rig.weights.offsets(), b.rig.weights.offsets());
  ASSERT_EQ(a.rig.weights.influences().size(), b.rig.weights.influences().size());
  for (std::size_t k = 0; k < a.rig.weights.influences().size(); ++k) {
    EXPECT_EQ(a.rig.weights.influences()[k].bone, b.rig.weights.influences()[k].bone);
    EXPECT_EQ(a.rig.weights.influences()[k].weight, b.rig.weights.influences()[k].weight);
  }
  EXPECT_EQ(a.rig.layout.kind, b.rig.layout.kind);
  EXPECT_EQ(a.rig.joints.size(), b.rig.joints.size());
  EXPECT_EQ(a.rig.limb_radius, b.rig.limb_radius);
  ASSERT_EQ(a.animations.size(), b.animations.size());
  for (std::size_t c = 0; c < a.animations.size(); ++c) {
    EXPECT_EQ(a.animations[c].name, b.animations[c].name);
    ASSERT_EQ(a.animations[c].frames.size(), b.animations[c].frames.size());
    for (std::size_t f = 0; f < a.animations[c].frames.size(); ++f) {
      const Frame& fa = a.animations[c].frames[f];
      const Frame& fb = b.animations[c].frames[f];
      EXPECT_EQ(fa.time_s, fb.time_s);
      EXPECT_EQ(fa.angle_deg, fb.angle_deg);
      ASSERT_EQ(fa.pose.local.size(), fb.pose.local.size());
      for (std::size_t i = 0; i < fa.pose.local.size(); ++i)
        ASSERT_TRUE(same_bits(fa.pose.local[i], fb.pose.local[i]))
            << "clip " << c << " frame " << f << " bone " << i;
    }
  }
}

void expect_same_warnings(const WarningLog& a, const WarningLog& b) {
  EXPECT_EQ(a.counts(), b.counts());
  EXPECT_EQ(a.examples(), b.examples());
}

TEST(IsolatedImport, TheCharacterComesBackAsAnImportInThisProcessGivesIt) {
  if (!fs::exists(kCharacter)) GTEST_SKIP() << kCharacter << " missing (assimp-testmodels)";
  // A log that already holds examples: the child's warnings must be counted and capped as
  // if the import had added them here.
  WarningLog isolated_log, in_process_log;
  for (WarningLog* log : {&isolated_log, &in_process_log})
    for (int i = 0; i < 3; ++i) log->add("degenerate_triangles_dropped", "earlier");
  const Scene isolated = import_rig_scene(kCharacter, {}, &isolated_log);
  const Scene local = import_rig_scene(kCharacter, in_process(), &in_process_log);
  EXPECT_EQ(isolated.rig.bind_mesh.vertex_count(), 2633u);
  EXPECT_GE(isolated.rig.skeleton.bone_count(), 20u);
  ASSERT_FALSE(isolated.animations.empty());
  expect_same_scene(isolated, local);
  expect_same_warnings(isolated_log, in_process_log);
}

TEST(IsolatedImport, WarningsOfTheChildAreCountedAndCappedHere) {
  // The generated cylinder as Collada with every skin weight scaled by 1.5: each vertex is
  // normalised with a "weights_normalised" warning, many more than the log keeps examples of.
  const fs::path dir = scratch_folder("warnings");
  CylinderParams params;
  params.rings = 12;
  params.segments = 8;
  const fs::path file = dir / "tube.dae";
  export_rig_scene(file, make_cylinder_scene(params), Overwrite::kNo);
  std::stringstream text;
  text << std::ifstream(file).rdbuf();
  std::string dae = text.str();
  const std::size_t array = dae.find("-skin-weights-array\"");
  ASSERT_NE(array, std::string::npos) << "no skin weights array in the exported file";
  const std::size_t begin = dae.find('>', array) + 1;
  const std::size_t end = dae.find('<', begin);
  std::istringstream values(dae.substr(begin, end - begin));
  std::string scaled;
  for (double w; values >> w;) scaled += fmt::format("{} ", 1.5 * w);
  dae.replace(begin, end - begin, scaled);
  std::ofstream(file, std::ios::trunc) << dae;

  WarningLog isolated_log, in_process_log;
  const Scene isolated = import_rig_scene(file, {}, &isolated_log);
  const Scene local = import_rig_scene(file, in_process(), &in_process_log);
  EXPECT_GT(in_process_log.count("weights_normalised"), 20u);
  expect_same_scene(isolated, local);
  expect_same_warnings(isolated_log, in_process_log);
  fs::remove_all(dir);
}

TEST(IsolatedImport, AnErrorOfTheImportComesBackWithItsMessage) {
  // An OBJ with a vertex and no face: Assimp reads it, the conversion finds no mesh.
  const fs::path dir = scratch_folder("error");
  const fs::path file = dir / "point.obj";
  std::ofstream(file) << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  std::string isolated, local;
  try {
    import_rig_scene(file);
  } catch (const InputError& e) {
    isolated = e.what();
  }
  try {
    import_rig_scene(file, in_process());
  } catch (const InputError& e) {
    local = e.what();
  }
  EXPECT_THAT(isolated, HasSubstr("point.obj"));
  EXPECT_EQ(isolated, local);
  fs::remove_all(dir);
}

TEST(IsolatedImport, AChildKilledByASignalIsAnInputErrorNamingTheFileAndTheSignal) {
  // Assimp 5.2's FBX converter fails an ai_assert on this file and aborts (signal 6; under
  // a sanitizer the same abort).
  const fs::path file = fs::path(CCM_SOURCE_DIR) / "tests/kernel/data/fbx_converter_abort.fbx";
  try {
    import_rig_scene(file);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message,
                HasSubstr(file.string() + ": the importer died on this file: signal 6 (Aborted)"));
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // ... and the child is reaped: no zombie left behind.
  EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD);
}

TEST(IsolatedImport, AChildPastItsTimeLimitIsKilled) {
  if (!fs::exists(kCharacter)) GTEST_SKIP() << kCharacter << " missing (assimp-testmodels)";
  RigImportOptions options;
  options.child_time_limit_s = 1e-6;  // no import finishes in a microsecond
  try {
    import_rig_scene(kCharacter, options);
    FAIL() << "finished";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(kCharacter.string() + ": the importer did not finish this "
                                                          "file within 1e-06 s"));
  }
  EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1);
  options.child_time_limit_s = 0.0;
  EXPECT_THROW(import_rig_scene(kCharacter, options), InputError);
}

TEST(IsolatedImport, AChildOutOfItsMemoryIsAnInputError) {
#ifdef CCM_TEST_UNDER_ASAN
  GTEST_SKIP() << "no address-space limit under AddressSanitizer";
#endif
  // A 100,000-vertex tube: its import needs far more than 1 MiB of new address space. The
  // limit counts address space, and the child may reuse this process's free heap, so the
  // file is written by a child of the test (exporting it here would leave the heap an import
  // of it fits in).
  const fs::path dir = scratch_folder("memory");
  const fs::path file = dir / "big.glb";
  const pid_t writer = ::fork();
  ASSERT_GE(writer, 0);
  if (writer == 0) {
    CylinderParams params;
    params.rings = 500;
    params.segments = 200;
    export_rig_scene(file, make_cylinder_scene(params), Overwrite::kNo);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(writer, &status, 0), writer);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  RigImportOptions options;
  options.child_memory_limit_mib = 1;
  try {
    import_rig_scene(file, options);
    FAIL() << "imported within 1 MiB";
  } catch (const InputError& e) {
    // Where the allocation fails decides the words: Assimp's own bad_alloc report, ours, or
    // the runtime's abort. Each names the file.
    const std::string message = e.what();
    EXPECT_THAT(message, HasSubstr(file.string() + ": ")) << message;
    EXPECT_TRUE(message.find("memory") != std::string::npos ||
                message.find("bad_alloc") != std::string::npos ||
                message.find("died on this file") != std::string::npos)
        << message;
  }
  // The limit is the child's: with the default one the same file imports.
  EXPECT_EQ(import_rig_scene(file).rig.bind_mesh.vertex_count(), 100002u);
  fs::remove_all(dir);
}

TEST(IsolatedImport, ImportsOnParallelThreadsEachGetTheirOwnScene) {
  // Each thread's child must hold no other thread's pipe open (that reader would wait for it).
  const fs::path dir = scratch_folder("threads");
  std::vector<fs::path> files;
  std::vector<std::size_t> expected;
  for (int rings : {6, 9, 12, 15}) {
    CylinderParams params;
    params.rings = rings;
    params.segments = 8;
    files.push_back(dir / ("tube" + std::to_string(rings) + ".glb"));
    export_rig_scene(files.back(), make_cylinder_scene(params), Overwrite::kNo);
    expected.push_back(import_rig_scene(files.back(), in_process()).rig.bind_mesh.vertex_count());
  }
  std::vector<std::size_t> got(files.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < files.size(); ++i)
    threads.emplace_back([&, i] {
      for (int repeat = 0; repeat < 5; ++repeat)
        got[i] = import_rig_scene(files[i]).rig.bind_mesh.vertex_count();
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(got, expected);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ccm
