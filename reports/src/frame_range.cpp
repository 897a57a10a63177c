#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <ccm/reports/frame_label.hpp>
#include <ccm/reports/frame_range.hpp>
#include <cmath>

namespace ccm::reports {

double range_coordinate(const RunRecord& run, const FrameRecord& frame) {
  return is_clip(run) ? frame.time_s : frame.angle_deg;
}

bool takes_animation(const FrameRange& range, const RunRecord& run) {
  return range.animations.empty() || std::find(range.animations.begin(), range.animations.end(),
                                               run.animation) != range.animations.end();
}

bool in_range(const FrameRange& range, const RunRecord& run, const FrameRecord& frame) {
  if (!takes_animation(range, run)) return false;
  const double x = range_coordinate(run, frame);
  return x >= range.from && x <= range.through;
}

std::string describe_range(const FrameRange& range, bool clip) {
  const std::string animations = range.animations.empty()
                                     ? std::string()
                                     : fmt::format("{}", fmt::join(range.animations, ", "));
  const char* unit = clip ? "s" : "deg";
  std::string span;
  if (std::isfinite(range.from) && std::isfinite(range.through))
    span = fmt::format("{:g}-{:g} {}", range.from, range.through, unit);
  else if (std::isfinite(range.from))
    span = fmt::format("from {:g} {}", range.from, unit);
  else if (std::isfinite(range.through))
    span = fmt::format("through {:g} {}", range.through, unit);
  if (animations.empty()) return span.empty() ? "every frame" : "every animation " + span;
  return span.empty() ? animations : animations + " " + span;
}

std::optional<double> frame_metric(const FrameRecord& frame, std::string_view name) {
  const auto it = frame.metrics.find(std::string(name));
  if (it == frame.metrics.end()) return std::nullopt;
  return it->second;
}

}  // namespace ccm::reports
