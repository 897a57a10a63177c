#include <fmt/format.h>

#include <algorithm>
#include <ccm/reports/frame_label.hpp>

namespace ccm::reports {

bool is_clip(const RunRecord& run) {
  return std::any_of(run.frames.begin(), run.frames.end(),
                     [](const FrameRecord& f) { return f.time_s != 0.0; });
}

bool is_clip(const Animation& animation) {
  return std::any_of(animation.frames.begin(), animation.frames.end(),
                     [](const Frame& f) { return f.time_s != 0.0; });
}

std::string frame_label(double angle_deg, double time_s, bool clip) {
  return clip ? fmt::format("{:.3g} s", time_s) : fmt::format("{:g} deg", angle_deg);
}

}  // namespace ccm::reports
