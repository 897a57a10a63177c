#pragma once
// The cylinders the benchmarks run on, generated once per size and kept for the whole run
// (generating a million-vertex tube costs more than many frames of any deformer).
#include <ccm/kernel/scene.hpp>
#include <cstdint>
#include <vector>

namespace ccm::bench {

// Roughly square grids (rings ~ segments) so the tube keeps the same shape at every size;
// the actual vertex count is rings * segments + 2 and is what SetComplexityN receives.
struct CylinderSize {
  std::int64_t nominal_vertices;  // the benchmark argument: 1000, 10000, ...
  int rings;
  int segments;
};

const std::vector<CylinderSize>& cylinder_sizes();
const std::vector<std::int64_t>& nominal_vertex_counts();

// The cylinder whose nominal size is `nominal_vertices`; throws std::invalid_argument for a
// size not in cylinder_sizes(). Thread-safe is not needed: benchmarks run one at a time.
const Scene& cylinder_scene(std::int64_t nominal_vertices);

// The bend pose every per-frame benchmark deforms to (elbow at `angle_deg` about +z).
Pose bend_pose(const Scene& scene, double angle_deg);

}  // namespace ccm::bench
