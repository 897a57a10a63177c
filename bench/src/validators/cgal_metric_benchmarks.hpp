#pragma once
// Single CGAL Polygon Mesh Processing metrics, timed on their own (the suite's validator runs
// them all inside one measure() call). CGAL stays inside cgal_metric_benchmarks.cpp, the one
// translation unit of the bench that compiles it.
#include <benchmark/benchmark.h>

#include <ccm/core/mesh.hpp>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace ccm::bench {

struct CgalMetricBenchmark {
  std::string name;
  // Times the metric on `positions` (topology of `bind_mesh`); `reference` is the shape
  // distances are measured against. Checks its result once, before timing.
  std::function<void(benchmark::State&, const Mesh& bind_mesh, std::span<const Vec3> positions,
                     std::span<const Vec3> reference)>
      run;
};

const std::vector<CgalMetricBenchmark>& cgal_metric_benchmarks();

}  // namespace ccm::bench
