#include <algorithm>
#include <ccm/rigging/joint_estimation.hpp>
#include <ccm/rigging/rig_completion.hpp>
#include <vector>

namespace ccm {
namespace {

// The unit distance metrics are reported in: the median joint bind radius, or half the
// mesh's smallest extent without a joint.
double limb_radius_of(const Rig& rig) {
  std::vector<double> radii;
  for (const Joint& j : rig.joints) radii.push_back(j.bind_radius);
  double radius = 0.0;
  if (!radii.empty()) {
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    radius = radii[radii.size() / 2];
  } else {
    Eigen::AlignedBox3d box;
    for (const Vec3& p : rig.bind_mesh.positions) box.extend(p);
    radius = 0.5 * box.sizes().minCoeff();
  }
  Eigen::AlignedBox3d bounds;
  for (const Vec3& p : rig.bind_mesh.positions) bounds.extend(p);
  // A radius far below the model's size is a joint on a seam, not a limb: use the size.
  if (!(radius > 1e-6 * bounds.diagonal().norm()))
    radius = std::max(0.05 * bounds.diagonal().norm(), 1e-12);
  return radius;
}

// Every method needs a clip to run: the generated bend sweep where there are joints, else
// the bind pose (rigid parts only, nothing to bend).
void add_default_animation(Scene& scene, const GeneratedBendSweep& sweep) {
  if (scene.animations.empty() && !scene.rig.joints.empty())
    scene.animations.push_back(joint_bend_sweep(scene.rig, sweep));
  if (scene.animations.empty())
    scene.animations.push_back(
        Animation{"bind", {Frame{0.0, 0.0, Pose::identity(scene.rig.skeleton.bone_count())}}});
}

}  // namespace

void complete_rig(Scene& scene, const RiggingOptions& options, const std::string& source,
                  WarningLog* warnings) {
  Rig& rig = scene.rig;
  rig.joints = estimate_joints(rig.bind_mesh, rig.skeleton, rig.weights);
  rig.limb_radius = limb_radius_of(rig);
  rig.layout = build_auto_ccm_layout(rig.bind_mesh, rig.weights, options.layout, source, warnings);
  add_default_animation(scene, options.sweep);
  validate_rig(rig);
}

}  // namespace ccm
