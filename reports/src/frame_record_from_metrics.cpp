#include "frame_record_from_metrics.hpp"

namespace ccm::reports::detail {
namespace {

void put(FrameRecord& frame, const std::string& name, const validators::Metric& metric) {
  frame.metrics[name] = metric.value;
  if (!metric.reason.empty()) frame.null_reasons[name] = metric.reason;
}

}  // namespace

void add_frame_metrics(const validators::FrameMetrics& m, FrameRecord& frame) {
  put(frame, "volume", m.volume);
  put(frame, "volume_ratio", m.volume_ratio);
  put(frame, "self_intersections", m.self_intersections);
  put(frame, "rms_to_reference", m.rms_to_reference);
  put(frame, "max_to_reference", m.max_to_reference);
  put(frame, "hausdorff_to_reference", m.hausdorff_to_reference);
  put(frame, "joint_min_distance_ratio", m.joint_min_distance_ratio);
  put(frame, "max_dihedral_deg", m.max_dihedral_deg);
  put(frame, "edge_strain_max", m.edge_strain_max);
  put(frame, "edge_strain_rms", m.edge_strain_rms);
  // Per joint too, so the wrist's candy wrapper is not hidden behind the elbow's value.
  for (const validators::JointMetrics& joint : m.joints) {
    put(frame, joint.name + "_min_distance_ratio", joint.min_distance_ratio);
    put(frame, joint.name + "_max_dihedral_deg", joint.max_dihedral_deg);
  }
}

}  // namespace ccm::reports::detail
