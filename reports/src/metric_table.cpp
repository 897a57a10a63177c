#include <array>
#include <ccm/reports/metric_table.hpp>

namespace ccm::reports {
namespace {

using validators::FrameMetrics;
using validators::JointMetrics;

// name, value, better, plotted, reference_has_own, distance_to_reference, note.
// The shape distance is the primary distance (the checks and heat maps use it); the
// vertex-to-vertex figures keep their report.json keys (baselines of schema 1 compare with
// them) and say in the plots what they measure.
constexpr std::array kFrameMetrics{
    FrameMetricInfo{"volume", &FrameMetrics::volume, Better::kEqual, false, false, false},
    FrameMetricInfo{metric::kVolumeRatio, &FrameMetrics::volume_ratio, Better::kCloserToOne, true,
                    true, false},
    FrameMetricInfo{metric::kSelfIntersections, &FrameMetrics::self_intersections, Better::kLower,
                    true, true, false},
    FrameMetricInfo{metric::kSurfaceDistanceRms, &FrameMetrics::surface_distance_rms,
                    Better::kLower, true, false, true, "shape: point to surface, both ways"},
    FrameMetricInfo{metric::kSurfaceDistanceMax, &FrameMetrics::surface_distance_max,
                    Better::kLower, true, false, true, "shape: point to surface, both ways"},
    FrameMetricInfo{metric::kRmsToReference, &FrameMetrics::rms_to_reference, Better::kLower, true,
                    false, true, "vertex to vertex: correspondence and shape"},
    FrameMetricInfo{"max_to_reference", &FrameMetrics::max_to_reference, Better::kLower, true,
                    false, true, "vertex to vertex: correspondence and shape"},
    FrameMetricInfo{"hausdorff_to_reference", &FrameMetrics::hausdorff_to_reference, Better::kLower,
                    true, false, true},
    FrameMetricInfo{metric::kJointMinDistanceRatio, &FrameMetrics::joint_min_distance_ratio,
                    Better::kHigher, true, true, false},
    FrameMetricInfo{metric::kMaxDihedralDeg, &FrameMetrics::max_dihedral_deg, Better::kLower, true,
                    false, false},
    FrameMetricInfo{"edge_strain_max", &FrameMetrics::edge_strain_max, Better::kLower, true, false,
                    false},
    FrameMetricInfo{"edge_strain_rms", &FrameMetrics::edge_strain_rms, Better::kLower, false, false,
                    false},
};

constexpr std::array kJointMetrics{
    JointMetricInfo{"min_distance_ratio", &JointMetrics::min_distance_ratio,
                    metric::kJointMinDistanceRatio},
    JointMetricInfo{"max_dihedral_deg", &JointMetrics::max_dihedral_deg, metric::kMaxDihedralDeg},
};

}  // namespace

std::span<const FrameMetricInfo> frame_metric_table() {
  return kFrameMetrics;
}

std::span<const JointMetricInfo> joint_metric_table() {
  return kJointMetrics;
}

}  // namespace ccm::reports
