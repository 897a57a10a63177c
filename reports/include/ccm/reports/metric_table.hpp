#pragma once
// The per-frame metrics of report.json, each listed once: its name, where the validators'
// FrameMetrics holds it, which way it improves, and how the reports use it. report.json's
// frame records, `ccm-suite validate`'s table, the plots and `compare`'s tolerances of the
// reference's own figures all read this table, so a new metric is one row here (and one
// [tolerances.<name>] in scenarios/default.toml, whose `better` should say the same).
#include <ccm/reports/scenario.hpp>
#include <ccm/validators/frame_metrics.hpp>
#include <span>
#include <string_view>

namespace ccm::reports {

struct FrameMetricInfo {
  std::string_view name;
  validators::Metric validators::FrameMetrics::*value;
  Better better;  // the direction, as scenarios/default.toml's [tolerances.<name>] states it
  bool plotted;   // a plot per scene and animation (metric_plots.hpp)
  // The report also holds the reference shape's own value as "reference_<name>" (drawn
  // dashed in the plots and judged with <name>'s tolerance).
  bool reference_has_own;
  // A distance to the reference: the reference's own value is 0 wherever the method's is
  // defined.
  bool distance_to_reference;
  // Said beside the name where the name alone misleads (plot titles and axes); "" for none.
  std::string_view note = {};
};

// Per joint, as "<joint>_<suffix>": the elbow's and the wrist's values apart, judged with
// the tolerance of the metric over all joints.
struct JointMetricInfo {
  std::string_view suffix;
  validators::Metric validators::JointMetrics::*value;
  std::string_view all_joints;  // the FrameMetrics metric that is the extreme over all joints
};

// Every frame metric, in report order.
std::span<const FrameMetricInfo> frame_metric_table();
std::span<const JointMetricInfo> joint_metric_table();

// The metrics named in code (checks, claims, captions), so a rename is one edit.
namespace metric {
inline constexpr std::string_view kVolumeRatio = "volume_ratio";
inline constexpr std::string_view kSelfIntersections = "self_intersections";
inline constexpr std::string_view kSurfaceDistanceRms = "surface_distance_rms";
inline constexpr std::string_view kSurfaceDistanceMax = "surface_distance_max";
inline constexpr std::string_view kRmsToReference = "rms_to_reference";
inline constexpr std::string_view kJointMinDistanceRatio = "joint_min_distance_ratio";
inline constexpr std::string_view kMaxDihedralDeg = "max_dihedral_deg";
// Not a validator's: the deformer's time per frame, plotted after the table's metrics.
inline constexpr std::string_view kFrameMs = "frame_ms";
}  // namespace metric

}  // namespace ccm::reports
