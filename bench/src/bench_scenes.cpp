#include "bench_scenes.hpp"

#include <fmt/format.h>

#include <ccm/core/animation.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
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
    for (const CylinderSize& s : cylinder_sizes()) c.push_back(s.nominal_size);
    return c;
  }();
  return counts;
}

const std::vector<CylinderSize>& cylinder_triangle_sizes() {
  // 2 (rings - 1) segments + 2 segments triangles: 10080 and 100352.
  static const std::vector<CylinderSize> sizes = {{10000, 72, 70}, {100000, 224, 224}};
  return sizes;
}

const Scene& cylinder_grid(int rings, int segments) {
  static std::map<std::pair<int, int>, std::unique_ptr<Scene>> cache;
  const auto key = std::make_pair(rings, segments);
  if (auto it = cache.find(key); it != cache.end()) return *it->second;
  CylinderParams params;
  params.rings = rings;
  params.segments = segments;
  return *cache.emplace(key, std::make_unique<Scene>(make_cylinder_scene(params))).first->second;
}

namespace {
const Scene& scene_of_size(const std::vector<CylinderSize>& sizes, std::int64_t nominal,
                           const char* unit) {
  for (const CylinderSize& s : sizes)
    if (s.nominal_size == nominal) return cylinder_grid(s.rings, s.segments);
  throw std::invalid_argument(
      fmt::format("bench: no cylinder of nominal size {} {}", nominal, unit));
}
}  // namespace

const Scene& cylinder_scene(std::int64_t nominal_vertices) {
  return scene_of_size(cylinder_sizes(), nominal_vertices, "vertices");
}

const Scene& cylinder_scene_with_triangles(std::int64_t nominal_triangles) {
  return scene_of_size(cylinder_triangle_sizes(), nominal_triangles, "triangles");
}

Pose bend_pose(const Scene& scene, double angle_deg) {
  const Animation bend =
      rotation_sweep("bench_bend", scene.rig.skeleton, 1, Vec3::UnitZ(), {angle_deg});
  return bend.frames.front().pose;
}

}  // namespace ccm::bench
