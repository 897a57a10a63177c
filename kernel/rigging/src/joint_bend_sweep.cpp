#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/rigging/joint_bend_sweep.hpp>
#include <cmath>

namespace ccm {

Animation joint_bend_sweep(const Rig& rig, const GeneratedBendSweep& sweep,
                           const std::string& name) {
  std::vector<const Joint*> chosen;
  if (sweep.joints.empty()) {
    for (const Joint& j : rig.joints) chosen.push_back(&j);
  } else {
    for (const std::string& wanted : sweep.joints) {
      const Joint* found = nullptr;
      for (const Joint& j : rig.joints)
        if (j.name == wanted) found = &j;
      if (!found) {
        std::string names;
        for (const Joint& j : rig.joints) names += (names.empty() ? "" : ", ") + j.name;
        throw InputError(fmt::format("{}: no joint called '{}' to bend (joints: {})", rig.name,
                                     wanted, names.empty() ? "none" : names));
      }
      chosen.push_back(found);
    }
  }
  // Bend axes in each child bone's local frame, fixed once: the rotation R_i is applied after
  // L_i, so a world axis a maps to B_i^-1 a (B_i's linear part).
  std::vector<Vec3> local_axis;
  for (const Joint* j : chosen) {
    Vec3 world = j->limb_axis.cross(Vec3::UnitY());
    if (world.norm() < 1e-6) world = j->limb_axis.cross(Vec3::UnitZ());
    const Eigen::Matrix3d to_local = rig.skeleton.world_bind()[j->child_bone].linear().inverse();
    local_axis.push_back((to_local * world.normalized()).normalized());
  }
  Animation anim{name, {}};
  for (const double angle : angle_sweep(sweep.first_deg, sweep.last_deg, sweep.step_deg)) {
    Frame f;
    f.angle_deg = angle;
    f.pose = Pose::identity(rig.skeleton.bone_count());
    for (std::size_t k = 0; k < chosen.size(); ++k)
      f.pose.local[chosen[k]->child_bone] =
          Affine(Eigen::AngleAxisd(angle * M_PI / 180.0, local_axis[k]));
    anim.frames.push_back(std::move(f));
  }
  return anim;
}

}  // namespace ccm
