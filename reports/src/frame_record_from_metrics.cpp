#include "frame_record_from_metrics.hpp"

#include <ccm/reports/metric_table.hpp>
#include <string>

namespace ccm::reports::detail {
namespace {

void put(FrameRecord& frame, const std::string& name, const validators::Metric& metric) {
  frame.metrics[name] = metric.value;
  if (!metric.reason.empty()) frame.null_reasons[name] = metric.reason;
}

}  // namespace

void add_frame_metrics(const validators::FrameMetrics& m, FrameRecord& frame) {
  for (const FrameMetricInfo& info : frame_metric_table())
    put(frame, std::string(info.name), m.*info.value);
  // Per joint too, so the wrist's candy wrapper is not hidden behind the elbow's value.
  for (const validators::JointMetrics& joint : m.joints)
    for (const JointMetricInfo& info : joint_metric_table())
      put(frame, joint.name + "_" + std::string(info.suffix), joint.*info.value);
}

}  // namespace ccm::reports::detail
