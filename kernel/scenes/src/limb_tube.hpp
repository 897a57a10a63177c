#pragma once
// Private to the kernel: the shared recipe of the generated scenes. A limb is a closed tube
// along +x whose rings carry the same weights all round, with joints where two bones blend.
#include <ccm/core/rig.hpp>
#include <ccm/rigging/limb_layout_options.hpp>
#include <functional>

namespace ccm::detail {

struct LimbJointSpec {
  std::string name;
  int parent_bone = 0, child_bone = 1;
  double x = 0.0;  // joint position along the tube
  double blend_half_width = 0.0;
  double bind_radius = 0.0;
};

struct LimbSpec {
  std::string name;
  int rings = 0, segments = 0;
  double length = 0.0;
  // Cross-section (y, z) at position x and angle theta; theta = 90 degrees is +y.
  std::function<Eigen::Vector2d(double x, double theta)> section;
  std::vector<Bone> bones;
  std::vector<LimbJointSpec> joints;  // in order along x, blend zones must not overlap
  LimbLayoutOptions layout{};
  // Biceps cluster: rings within [biceps_x0, biceps_x1] on the +y side within half-angle.
  double biceps_x0 = 0.0, biceps_x1 = 0.0, biceps_half_angle = 0.0;
  double limb_radius = 1.0;
};

// Angle of segment j: offset by half a step so that +y falls between two segments and the
// inner-elbow sample cluster is symmetric about the bend plane.
double segment_angle(int j, int segments);

Rig build_limb_rig(const LimbSpec& spec);

}  // namespace ccm::detail
