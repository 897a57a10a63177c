#pragma once
// How a frame is named to people: a generated sweep's frames by their angle ("30 deg"), an
// imported clip's by their time ("0.533 s"). A clip's frames all carry angle 0, so labelling
// them by angle would name every frame alike.
#include <ccm/core/animation.hpp>
#include <ccm/reports/report.hpp>
#include <string>

namespace ccm::reports {

// A clip: some frame has a non-zero time (generated sweeps leave every time at 0).
bool is_clip(const RunRecord& run);
bool is_clip(const Animation& animation);

std::string frame_label(double angle_deg, double time_s, bool clip);
inline std::string frame_label(const FrameRecord& frame, bool clip) {
  return frame_label(frame.angle_deg, frame.time_s, clip);
}

}  // namespace ccm::reports
