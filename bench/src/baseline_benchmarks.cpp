#include "baseline_benchmarks.hpp"

#include <benchmark/benchmark.h>

#include <ccm/deform/lbs.hpp>
#include <vector>

#include "bench_scenes.hpp"
#include "output_check.hpp"
#include "plain_skinning.hpp"

namespace ccm::bench {
namespace {

constexpr double kBenchBendDeg = 90.0;  // the deformer benchmarks' pose
// The plain loop and the kernel differ only by rounding (summation order).
constexpr double kSameResultTolerance = 1e-9;

void baseline_lbs(benchmark::State& state) {
  const Scene& scene = cylinder_scene(state.range(0));
  const Rig& rig = scene.rig;
  const Pose pose = bend_pose(scene, kBenchBendDeg);
  std::vector<Vec3> out(rig.bind_mesh.vertex_count());
  plain_linear_blend_skinning(rig, pose, out);
  std::vector<Vec3> kernel(out.size());
  LinearBlendSkinning(rig).deform(pose, kernel);
  if (auto error = compare_positions("baseline LBS vs the kernel's LBS", out, kernel,
                                     kSameResultTolerance)) {
    state.SkipWithError(error->c_str());
    return;
  }
  for (auto _ : state) {
    plain_linear_blend_skinning(rig, pose, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  const auto n = static_cast<std::int64_t>(out.size());
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["vertices"] = static_cast<double>(n);
}

}  // namespace

void register_baseline_benchmarks() {
  auto* b = benchmark::RegisterBenchmark("baseline_lbs", baseline_lbs);
  b->ArgName("vertices")->MeasureProcessCPUTime()->UseRealTime()->Unit(benchmark::kMicrosecond);
  for (const std::int64_t n : nominal_vertex_counts()) b->Arg(n);
}

}  // namespace ccm::bench
