#include <algorithm>
#include <ccm/reports/run_memory_estimate.hpp>
#include <ccm/reports/scenario.hpp>
#include <cmath>

namespace ccm::reports {
namespace {

double sweep_frames(const AngleSweepSpec& sweep) {
  if (!(sweep.step_deg > 0.0)) return 1.0;
  return std::floor((sweep.last_deg - sweep.first_deg) / sweep.step_deg + 1e-9) + 2.0;
}

// Bytes per vertex that do not depend on the frame count (mesh, weights, CCM layout and
// bindings, PSD samples, validator, two ARAP solvers at once). Measured: `ccm-suite -j2 run
// --no-images` on a 200 x 100 cylinder (20,002 vertices, 16 frames, 4 methods) peaks at
// 236 MB resident; less ~40 MB of libraries and 38 MB of frames, 7.9 KB per vertex.
constexpr double kStaticBytesPerVertex = 8192.0;
// One deformed or reference frame: a Vec3 per vertex.
constexpr double kFrameBytesPerVertex = 3.0 * sizeof(double);

}  // namespace

double generated_vertex_count(const SceneSpec& scene) {
  return static_cast<double>(scene.rings) * static_cast<double>(scene.segments) + 2.0;
}

double longest_animation_frames(const SceneSpec& scene) {
  double frames = sweep_frames(scene.bend);
  if (scene.kind == SceneKind::kArm) frames = std::max(frames, sweep_frames(scene.twist));
  return frames;
}

double estimated_run_bytes(const SceneSpec& scene, std::size_t methods) {
  const double frames = longest_animation_frames(scene);
  return generated_vertex_count(scene) *
         (kStaticBytesPerVertex +
          kFrameBytesPerVertex * frames * (static_cast<double>(methods) + 1.0));
}

}  // namespace ccm::reports
