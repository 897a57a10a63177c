#include "validator_benchmarks.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <ccm/deform/lbs.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <cmath>
#include <map>
#include <memory>

#include "bench_scenes.hpp"
#include "cgal_metric_benchmarks.hpp"
#include "plain_skinning.hpp"

namespace ccm::bench {
namespace {

const int kBendsDeg[] = {0, 90};

// The frame a validator measures, and a reference for it (DQS stands in for the ARAP
// reference: the distance costs the same whatever shape it is measured against).
struct ValidatorFrame {
  Pose pose;
  std::vector<Vec3> positions;
  std::vector<Vec3> reference;
};

const ValidatorFrame& validator_frame(std::int64_t triangles, int bend_deg) {
  static std::map<std::pair<std::int64_t, int>, ValidatorFrame> cache;
  const auto key = std::make_pair(triangles, bend_deg);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const Scene& scene = cylinder_scene_with_triangles(triangles);
  ValidatorFrame f;
  f.pose = bend_pose(scene, bend_deg);
  f.positions = plain_linear_blend_skinning(scene.rig, f.pose);
  f.reference = plain_dual_quaternion_skinning(scene.rig, f.pose);
  return cache[key] = std::move(f);
}

// Which Hausdorff distance a validate_frame benchmark measures: none, the suite's default
// (shared faces) or CGAL's bounded-error one.
enum class HausdorffRun { kNone, kSharedFaces, kCgal };

const validators::FrameValidator& frame_validator(std::int64_t triangles, HausdorffRun hausdorff) {
  static std::map<std::pair<std::int64_t, HausdorffRun>,
                  std::unique_ptr<validators::FrameValidator>>
      cache;
  const auto key = std::make_pair(triangles, hausdorff);
  if (auto it = cache.find(key); it != cache.end()) return *it->second;
  validators::ValidatorOptions options;
  options.compute_hausdorff = hausdorff != HausdorffRun::kNone;
  options.hausdorff_method = hausdorff == HausdorffRun::kCgal
                                 ? validators::HausdorffMethod::kCgal
                                 : validators::HausdorffMethod::kSharedFaces;
  auto v = std::make_unique<validators::FrameValidator>(
      cylinder_scene_with_triangles(triangles).rig, options);
  return *cache.emplace(key, std::move(v)).first->second;
}

// The suite's own measure() must agree with what the bench knows about the frame: the bind
// pose has volume ratio 1 and no self-intersections; the reference distance of any frame is
// the per-vertex distance the bench computes itself.
std::optional<std::string> check_metrics(const validators::FrameMetrics& m, const ValidatorFrame& f,
                                         int bend_deg, double limb_radius) {
  if (!m.volume_ratio.defined() || !m.rms_to_reference.defined() || !m.self_intersections.defined())
    return "validate_frame: a metric is undefined on the closed cylinder";
  if (bend_deg == 0 &&
      (std::abs(*m.volume_ratio.value - 1.0) > 1e-9 || *m.self_intersections.value != 0.0))
    return fmt::format("validate_frame: bind pose has volume ratio {} and {} intersections",
                       *m.volume_ratio.value, *m.self_intersections.value);
  double sum = 0.0;
  for (std::size_t v = 0; v < f.positions.size(); ++v)
    sum += (f.positions[v] - f.reference[v]).squaredNorm();
  const double rms = std::sqrt(sum / static_cast<double>(f.positions.size())) / limb_radius;
  if (std::abs(rms - *m.rms_to_reference.value) > 1e-9 * std::max(1.0, rms))
    return fmt::format("validate_frame: RMS to reference {} but the bench computes {}",
                       *m.rms_to_reference.value, rms);
  return std::nullopt;
}

void validate_frame(benchmark::State& state, HausdorffRun hausdorff) {
  const std::int64_t triangles = state.range(0);
  const int bend = static_cast<int>(state.range(1));
  const Scene& scene = cylinder_scene_with_triangles(triangles);
  const validators::FrameValidator& validator = frame_validator(triangles, hausdorff);
  const ValidatorFrame& f = validator_frame(triangles, bend);
  if (auto error = check_metrics(validator.measure(f.pose, f.positions, f.reference), f, bend,
                                 scene.rig.limb_radius)) {
    state.SkipWithError(error->c_str());
    return;
  }
  for (auto _ : state) {
    validators::FrameMetrics m = validator.measure(f.pose, f.positions, f.reference);
    benchmark::DoNotOptimize(m);
  }
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(scene.rig.bind_mesh.triangle_count()));
  state.counters["triangles"] = static_cast<double>(scene.rig.bind_mesh.triangle_count());
}

void validator_bind(benchmark::State& state) {
  const Scene& scene = cylinder_scene_with_triangles(state.range(0));
  for (auto _ : state) {
    validators::FrameValidator v(scene.rig);
    benchmark::DoNotOptimize(&v);
  }
  state.counters["triangles"] = static_cast<double>(scene.rig.bind_mesh.triangle_count());
}

template <class Function>
void register_per_size_and_pose(const std::string& name, Function f, bool with_pose = true) {
  auto* b = benchmark::RegisterBenchmark(name.c_str(), f);
  b->UseRealTime()->Unit(benchmark::kMillisecond);
  if (with_pose) {
    b->ArgNames({"triangles", "bend_deg"});
    for (const CylinderSize& s : cylinder_triangle_sizes())
      for (const int bend : kBendsDeg) b->Args({s.nominal_size, bend});
  } else {
    b->ArgName("triangles");
    for (const CylinderSize& s : cylinder_triangle_sizes()) b->Arg(s.nominal_size);
  }
}

}  // namespace

void register_validator_benchmarks() {
  register_per_size_and_pose("validator_bind", validator_bind, false);
  register_per_size_and_pose(
      "validate_frame", [](benchmark::State& s) { validate_frame(s, HausdorffRun::kSharedFaces); });
  register_per_size_and_pose("validate_frame_cgal_hausdorff",
                             [](benchmark::State& s) { validate_frame(s, HausdorffRun::kCgal); });
  register_per_size_and_pose("validate_frame_no_hausdorff",
                             [](benchmark::State& s) { validate_frame(s, HausdorffRun::kNone); });
  for (const CgalMetricBenchmark& m : cgal_metric_benchmarks())
    register_per_size_and_pose(m.name, [&m](benchmark::State& s) {
      const std::int64_t triangles = s.range(0);
      const int bend = static_cast<int>(s.range(1));
      const Scene& scene = cylinder_scene_with_triangles(triangles);
      const ValidatorFrame& f = validator_frame(triangles, bend);
      m.run(s, scene.rig.bind_mesh, f.positions, f.reference);
    });
}

}  // namespace ccm::bench
