// The cost of importing a rig in a forked child process (the default, kernel/io/src/
// child_process_call.cpp) against the same import in this process: a real 3.6k-vertex
// character from Debian's assimp-testmodels. Wall time, since the child's CPU time is not
// this process's. The difference is the isolation's overhead (docs/rigs.md).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <ccm/io/rig_import.hpp>
#include <filesystem>

namespace {

const std::filesystem::path kCharacter = "/usr/share/assimp/models/X/BCN_Epileptic.X";

// CPU seconds (user + system) of this process's waited-for children so far.
double children_cpu_s() {
  rusage usage{};
  ::getrusage(RUSAGE_CHILDREN, &usage);
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

void import_character(benchmark::State& state, bool isolate) {
  if (!std::filesystem::exists(kCharacter)) {
    state.SkipWithError("BCN_Epileptic.X missing (Debian's assimp-testmodels)");
    return;
  }
  ccm::RigImportOptions options;
  options.isolate = isolate;
  std::size_t vertices = 0;
  const double children_before = children_cpu_s();
  for (auto _ : state) {
    const ccm::Scene scene = ccm::import_rig_scene(kCharacter, options);
    vertices = scene.rig.bind_mesh.vertex_count();
    benchmark::DoNotOptimize(vertices);
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  // The CPU column is this process's; the child's own CPU time, per import, is this.
  state.counters["child_cpu_ms"] = benchmark::Counter(1e3 * (children_cpu_s() - children_before) /
                                                      static_cast<double>(state.iterations()));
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
