#pragma once
// What the steps of a run (matrix_run.cpp) hand one another, per animation of a bound scene:
// the reference shapes, then each method's deformed and measured frames, which the render step
// (animation_render.cpp) draws before the runs are appended to the report. (internal)
#include <ccm/core/scene.hpp>
#include <ccm/reports/matrix_run.hpp>
#include <ccm/reports/progress.hpp>
#include <ccm/reports/report.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <string>
#include <vector>

#include "reference_provider.hpp"

namespace ccm::reports::detail {

// What every step of a run reads, and the report it adds to.
struct RunState {
  const Scenario& scenario;
  const RunOptions& options;
  Progress& progress;
  Report& report;
  // "" before the first viewer, "ok" once its scripts are in the folder, else why not.
  std::string viewer_scripts;
};

// The reference of every frame of one animation: its shapes (empty: none, see solved's
// reason), its figures as every method's frame records start from them, and the solve's.
struct AnimationReferences {
  std::vector<std::vector<Vec3>> positions;
  std::vector<FrameRecord> records;
  std::vector<ReferenceFrame> solved;
};

// One method's frames of one animation.
struct MethodFrames {
  std::string method;
  std::vector<std::vector<Vec3>> positions;       // per frame
  std::vector<validators::FrameMetrics> metrics;  // per frame
  RunRecord record;
};

// The render step of one animation: every frame of every method in each of the scenario's
// views (images/, each frame's record), the reference's pictures in the sheets' columns, then
// the contact sheets, close-ups, heat maps and 3D viewer data, or for a shard the thumbnails
// and positions `merge` needs to write them. `methods` are the whole run's, in report order.
void render_animation(RunState& state, const Scene& scene, const Animation& animation,
                      const AnimationReferences& references, std::vector<MethodFrames>& runs,
                      const std::vector<std::string>& methods);

}  // namespace ccm::reports::detail
