// The cost of importing a rig in a forked child process (the default, kernel/io/src/
// child_process_call.cpp) against the same import in this process: a real 3.6k-vertex
// character from Debian's assimp-testmodels. Wall time, since the child's CPU time is not
// this process's. The difference is the isolation's overhead (docs/rigs.md).
#include <benchmark/benchmark.h>

#include <ccm/io/rig_import.hpp>
#include <filesystem>

namespace {

const std::filesystem::path kCharacter = "/usr/share/assimp/models/X/BCN_Epileptic.X";

void import_character(benchmark::State& state, bool isolate) {
  if (!std::filesystem::exists(kCharacter)) {
    state.SkipWithError("BCN_Epileptic.X missing (Debian's assimp-testmodels)");
    return;
  }
  ccm::RigImportOptions options;
  options.isolate = isolate;
  std::size_t vertices = 0;
  for (auto _ : state) {
    const ccm::Scene scene = ccm::import_rig_scene(kCharacter, options);
    vertices = scene.rig.bind_mesh.vertex_count();
    benchmark::DoNotOptimize(vertices);
  }
  state.counters["vertices"] = static_cast<double>(vertices);
}

BENCHMARK_CAPTURE(import_character, child_process, true)
    ->Name("rig_import/child_process")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(import_character, in_process, false)
    ->Name("rig_import/in_process")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
