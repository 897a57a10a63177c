#include <Eigen/Geometry>
#include <ccm/reports/joint_focus.hpp>
#include <cmath>

namespace ccm::reports {
namespace {

// Rotation of `child` in the frame of `parent` (the scale of imported transforms removed).
Eigen::Matrix3d relative_rotation(const Affine& parent, const Affine& child) {
  return (parent.inverse() * child).rotation();
}

}  // namespace

std::optional<std::size_t> most_moving_joint(const Rig& rig, const Animation& animation) {
  const std::vector<Affine>& bind = rig.skeleton.world_bind();
  std::optional<std::size_t> best;
  double best_angle = 1e-9;  // a joint must turn to be a focus
  std::vector<double> angles(rig.joints.size(), 0.0);
  for (const Frame& frame : animation.frames) {
    const std::vector<Affine> world = rig.skeleton.world_pose(frame.pose);
    for (std::size_t j = 0; j < rig.joints.size(); ++j) {
      const Joint& joint = rig.joints[j];
      if (joint.parent_bone < 0 || joint.child_bone < 0) continue;
      const auto p = static_cast<std::size_t>(joint.parent_bone);
      const auto c = static_cast<std::size_t>(joint.child_bone);
      if (p >= world.size() || c >= world.size()) continue;
      const Eigen::Matrix3d turn =
          relative_rotation(world[p], world[c]) * relative_rotation(bind[p], bind[c]).transpose();
      angles[j] = std::max(angles[j], Eigen::AngleAxisd(turn).angle());
    }
  }
  for (std::size_t j = 0; j < angles.size(); ++j)
    if (angles[j] > best_angle) {
      best_angle = angles[j];
      best = j;
    }
  return best;
}

std::vector<std::uint32_t> joint_neighbourhood(const Rig& rig, const Joint& joint, double reach) {
  const double radius = joint.bind_radius > 0.0 ? joint.bind_radius : rig.limb_radius;
  const double limit = reach * radius + joint.region_half_width;
  std::vector<std::uint32_t> out;
  const std::vector<Vec3>& positions = rig.bind_mesh.positions;
  for (std::size_t v = 0; v < positions.size(); ++v)
    if ((positions[v] - joint.centre).norm() <= limit) out.push_back(static_cast<std::uint32_t>(v));
  return out;
}

}  // namespace ccm::reports
