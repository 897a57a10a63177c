#pragma once
// Flattens the validators' FrameMetrics into report.json's metric map (internal).
#include <ccm/reports/report.hpp>
#include <ccm/validators/frame_metrics.hpp>

namespace ccm::reports::detail {

void add_frame_metrics(const validators::FrameMetrics& metrics, FrameRecord& frame);

}  // namespace ccm::reports::detail
