#pragma once
// Which frames of a run a check or claim looks at (FrameRange of the scenario), and how that
// range is named in a check's message.
#include <ccm/reports/report.hpp>
#include <ccm/reports/scenario.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace ccm::reports {

// The frame's pose coordinate a range is read in: the angle of a sweep, the time of a clip.
double range_coordinate(const RunRecord& run, const FrameRecord& frame);

// Whether the range takes this animation at all, and this frame of it.
bool takes_animation(const FrameRange& range, const RunRecord& run);
bool in_range(const FrameRange& range, const RunRecord& run, const FrameRecord& frame);

// "bend 30-120 deg", "bend, twist through 120 deg", "every frame".
std::string describe_range(const FrameRange& range, bool clip);

// The metric's value in a frame, or nullopt when absent or null.
std::optional<double> frame_metric(const FrameRecord& frame, std::string_view name);

}  // namespace ccm::reports
