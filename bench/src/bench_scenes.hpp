#pragma once
// The cylinders the benchmarks run on, generated once per size and kept for the whole run
// (generating a million-vertex tube costs more than many frames of any deformer).
#include <ccm/core/scene.hpp>
#include <cstdint>
#include <vector>

namespace ccm::bench {

// Roughly square grids (rings ~ segments) so the tube keeps the same shape at every size;
// the actual vertex count is rings * segments + 2 and is what SetComplexityN receives.
struct CylinderSize {
  std::int64_t nominal_size;  // the benchmark argument: vertices (or triangles) 1000, 10000, ...
  int rings;
  int segments;
};

const std::vector<CylinderSize>& cylinder_sizes();
const std::vector<std::int64_t>& nominal_vertex_counts();

// The cylinder whose nominal size is `nominal_vertices`; throws std::invalid_argument for a
// size not in cylinder_sizes(). Thread-safe is not needed: benchmarks run one at a time.
const Scene& cylinder_scene(std::int64_t nominal_vertices);

// The validators are sized in triangles (a tube has about two per vertex): 10k and 100k.
const std::vector<CylinderSize>& cylinder_triangle_sizes();
const Scene& cylinder_scene_with_triangles(std::int64_t nominal_triangles);

// Any grid, generated once and cached.
const Scene& cylinder_grid(int rings, int segments);

// The bend pose every per-frame benchmark deforms to (elbow at `angle_deg` about +z).
Pose bend_pose(const Scene& scene, double angle_deg);

}  // namespace ccm::bench
