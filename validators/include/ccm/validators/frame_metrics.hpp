#pragma once
// Everything measured on one deformed frame. Field names are the keys of report.json
// (issue 4). Distances are in units of Rig::limb_radius, angles in degrees.
#include <ccm/core/warnings.hpp>
#include <ccm/validators/metric.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace ccm::validators {

// The joint metrics of one Rig::joints entry.
struct JointMetrics {
  std::string name;
  // Smallest distance from the posed joint centre to the surface over the same in the bind
  // pose: below 1 the joint collapses (LBS's "candy wrapper" / collapsing elbow).
  Metric min_distance_ratio;
  // Largest fold angle (angle between the normals of the two faces of an edge; 0 = flat,
  // 180 = folded onto itself) among edges inside the joint region: the paper's cusp.
  Metric max_dihedral_deg;
};

struct FrameMetrics {
  Metric volume;              // enclosed volume (always positive for a sound mesh)
  Metric volume_ratio;        // volume / volume of the bind mesh measured the same way
  Metric self_intersections;  // intersecting face pairs (CGAL's definition)
  // Shape distance (surface_distance.hpp): each vertex of the frame to the reference's surface
  // and each vertex of the reference to the frame's, area weighted, both directions together.
  // The primary distance: it measures shape alone.
  Metric surface_distance_rms;
  Metric surface_distance_max;
  // Vertex to vertex: vertex i of the frame to vertex i of the reference. It measures
  // correspondence as well as shape (skin sliding along the limb counts too).
  Metric rms_to_reference;
  Metric max_to_reference;
  Metric hausdorff_to_reference;    // symmetric surface Hausdorff distance
  Metric joint_min_distance_ratio;  // the smallest over all joints
  Metric max_dihedral_deg;          // the largest over all joints
  Metric edge_strain_max;           // max |l / l0 - 1| over all edges
  Metric edge_strain_rms;           // RMS of |l / l0 - 1| over all edges

  std::vector<JointMetrics> joints;  // per joint, in Rig::joints order
  bool volume_capped = false;        // the bind mesh was open; its holes were filled once
  bool inward_oriented = false;      // the bind mesh's faces point inward; volumes are reported
                                     // as the enclosed (positive) volume all the same
  // Faces (bind-mesh triangle indices, ascending, unique) in at least one intersecting pair,
  // for the renderers to paint.
  std::vector<std::uint32_t> self_intersecting_faces;
  WarningLog warnings;
};

}  // namespace ccm::validators
