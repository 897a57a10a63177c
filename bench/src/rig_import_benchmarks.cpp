// The cost of importing a rig in a forked child process (the default, kernel/io/src/
// child_process_call.cpp) against the same import in this process: a real 3.6k-vertex
// character from Debian's assimp-testmodels (BCN_Epileptic.X: 2,633 vertices after welding). Wall
// time, since the child's CPU time is not this process's. The difference is the isolation's
// overhead (docs/rigs.md).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <ccm/io/rig_import.hpp>
#include <filesystem>

namespace {

const std::filesystem::path kCharacter = "/usr/share/assimp/models/X/BCN_Epileptic.X";

// CPU seconds (user, system) and minor page faults of this process's waited-for children.
struct ChildrenUsage {
  double user_s = 0.0;
  double system_s = 0.0;
  double minor_faults = 0.0;
};

ChildrenUsage children_usage() {
  rusage usage{};
  ::getrusage(RUSAGE_CHILDREN, &usage);
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return {seconds(usage.ru_utime), seconds(usage.ru_stime), static_cast<double>(usage.ru_minflt)};
}

void import_character(benchmark::State& state, bool isolate) {
  if (!std::filesystem::exists(kCharacter)) {
    state.SkipWithError("BCN_Epileptic.X missing (Debian's assimp-testmodels)");
    return;
  }
  ccm::RigImportOptions options;
  options.isolate = isolate;
  std::size_t vertices = 0;
  const ChildrenUsage before = children_usage();
  for (auto _ : state) {
    const ccm::Scene scene = ccm::import_rig_scene(kCharacter, options);
    vertices = scene.rig.bind_mesh.vertex_count();
    benchmark::DoNotOptimize(vertices);
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  // The CPU column is this process's; the child's own CPU time, per import, is this.
  // (Page faults: a child touches every page it allocates for the first time.)
  const ChildrenUsage after = children_usage();
  const auto per_import = [&](double total) {
    return total / static_cast<double>(state.iterations());
  };
  state.counters["child_user_ms"] = per_import(1e3 * (after.user_s - before.user_s));
  state.counters["child_sys_ms"] = per_import(1e3 * (after.system_s - before.system_s));
  state.counters["child_minor_faults"] = per_import(after.minor_faults - before.minor_faults);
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
