#include "bench_scenes.hpp"

#include <fmt/format.h>

#include <ccm/kernel/animation.hpp>
#include <ccm/kernel/cylinder_scene.hpp>
#include <map>
#include <memory>
#include <stdexcept>

namespace ccm::bench {

const std::vector<CylinderSize>& cylinder_sizes() {
  // Rings even, so the joint lies between two rings as the generator expects.
  static const std::vector<CylinderSize> sizes = {
      {1000, 32, 32},
      {10000, 100, 100},
      {100000, 316, 316},
      {1000000, 1000, 1000},
  };
  return sizes;
}

const std::vector<std::int64_t>& nominal_vertex_counts() {
  static const std::vector<std::int64_t> counts = [] {
    std::vector<std::int64_t> c;
    for (const CylinderSize& s : cylinder_sizes()) c.push_back(s.nominal_vertices);
    return c;
  }();
  return counts;
}

const Scene& cylinder_scene(std::int64_t nominal_vertices) {
  static std::map<std::int64_t, std::unique_ptr<Scene>> cache;
  if (auto it = cache.find(nominal_vertices); it != cache.end()) return *it->second;
  for (const CylinderSize& s : cylinder_sizes()) {
    if (s.nominal_vertices != nominal_vertices) continue;
    CylinderParams params;
    params.rings = s.rings;
    params.segments = s.segments;
    auto scene = std::make_unique<Scene>(make_cylinder_scene(params));
    return *cache.emplace(nominal_vertices, std::move(scene)).first->second;
  }
  throw std::invalid_argument(
      fmt::format("bench: no cylinder of nominal size {} vertices", nominal_vertices));
}

Pose bend_pose(const Scene& scene, double angle_deg) {
  const Animation bend =
      rotation_sweep("bench_bend", scene.rig.skeleton, 1, Vec3::UnitZ(), {angle_deg});
  return bend.frames.front().pose;
}

}  // namespace ccm::bench
