#include "deformer_benchmarks.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <map>
#include <memory>
#include <set>
#include <tuple>

#include "bench_scenes.hpp"
#include "deformer_methods.hpp"

namespace ccm::bench {
namespace {

constexpr double kBenchBendDeg = 90.0;
const int kThreadCounts[] = {1, 2};

// Bound deformers are kept across the calls Google Benchmark makes to one benchmark (it calls
// it again with more iterations), so binding a million vertices happens once.
const Deformer& bound_deformer(const DeformerMethod& method, std::int64_t nominal_vertices) {
  static std::map<std::pair<std::string, std::int64_t>, std::unique_ptr<Deformer>> cache;
  auto key = std::make_pair(method.name, nominal_vertices);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, method.bind(cylinder_scene(nominal_vertices))).first;
  return *it->second;
}

// Runs the method's check once per (method, size, threads); the error, if any, is kept.
std::optional<std::string> checked_once(const DeformerMethod& method, const Scene& scene,
                                        const Deformer& deformer, const Pose& pose,
                                        std::span<const Vec3> output, int threads) {
  static std::map<std::tuple<std::string, std::size_t, int>, std::optional<std::string>> done;
  auto key = std::make_tuple(method.name, output.size(), threads);
  if (auto it = done.find(key); it != done.end()) return it->second;
  return done[key] = method.check(scene, deformer, pose, output);
}

void deform_frame(benchmark::State& state, const DeformerMethod* method, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const std::int64_t nominal = state.range(0);
  const Scene& scene = cylinder_scene(nominal);
  method->prepare(scene);
  const Deformer& deformer = bound_deformer(*method, nominal);
  const Pose pose = bend_pose(scene, kBenchBendDeg);
  std::vector<Vec3> out(scene.rig.bind_mesh.vertex_count());
  deformer.deform(pose, out);
  if (auto error = checked_once(*method, scene, deformer, pose, out, threads)) {
    state.SkipWithError(error->c_str());
    return;
  }
  for (auto _ : state) {
    deformer.deform(pose, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  const auto n = static_cast<std::int64_t>(out.size());
  const double bytes_per_vertex = deformer.bytes_per_vertex();
  state.SetComplexityN(n);
  state.SetItemsProcessed(state.iterations() * n);
  state.SetBytesProcessed(
      static_cast<std::int64_t>(static_cast<double>(state.iterations() * n) * bytes_per_vertex));
  state.counters["vertices"] = static_cast<double>(n);
  state.counters["bytes_per_vertex"] = bytes_per_vertex;
  state.counters["tbb_threads"] = threads;
}

void bind_deformer(benchmark::State& state, const DeformerMethod* method) {
  const std::int64_t nominal = state.range(0);
  const Scene& scene = cylinder_scene(nominal);
  method->prepare(scene);
  for (auto _ : state) {
    auto deformer = method->bind(scene);
    benchmark::DoNotOptimize(deformer.get());
  }
  const auto n = static_cast<std::int64_t>(scene.rig.bind_mesh.vertex_count());
  state.SetComplexityN(n);
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["vertices"] = static_cast<double>(n);
}

}  // namespace

void register_deformer_benchmarks() {
  for (const DeformerMethod& method : deformer_methods()) {
    for (const int threads : kThreadCounts) {
      auto* b = benchmark::RegisterBenchmark(
          fmt::format("{}/tbb_threads:{}", method.name, threads).c_str(), deform_frame, &method,
          threads);
      // Process CPU time beside the wall time: cpu / real is the number of cores the run
      // really got, which says whether a missed 2-thread speed-up is the code or a busy box.
      b->ArgName("vertices")
          ->Complexity(benchmark::oN)
          ->MeasureProcessCPUTime()
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond);
      for (const std::int64_t n : nominal_vertex_counts()) b->Arg(n);
    }
    auto* bind = benchmark::RegisterBenchmark(fmt::format("{}_bind", method.name).c_str(),
                                              bind_deformer, &method);
    bind->ArgName("vertices")
        ->Complexity(benchmark::oN)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    for (const std::int64_t n : nominal_vertex_counts()) bind->Arg(n);
  }
}

}  // namespace ccm::bench
