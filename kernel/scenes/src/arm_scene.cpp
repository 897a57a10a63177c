#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <cmath>

#include "limb_tube.hpp"

namespace ccm {
namespace {

double smooth_between(double x, double x0, double x1, double a, double b) {
  const double t = std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
  return a + (b - a) * t * t * (3.0 - 2.0 * t);
}

}  // namespace

Scene make_arm_scene(const ArmParams& p) {
  const double elbow = p.upper_length;
  const double wrist = p.upper_length + p.forearm_length;
  const double length = wrist + p.hand_length;
  if (!(p.upper_length > 0 && p.forearm_length > 0 && p.hand_length > 0))
    throw InputError("arm: bone lengths must be positive");
  if (!(p.ellipticity > 0.0 && p.ellipticity <= 1.0))
    throw InputError("arm: ellipticity must be in (0, 1]");

  detail::LimbSpec spec;
  spec.name = "arm";
  spec.rings = p.rings;
  spec.segments = p.segments;
  spec.length = length;
  const double biceps_x0 = 0.2 * elbow, biceps_x1 = 0.75 * elbow;
  spec.section = [=](double x, double theta) {
    // Radius tapers shoulder -> elbow -> wrist, then widens slightly into the hand.
    double r = x < elbow   ? smooth_between(x, 0.0, elbow, p.shoulder_radius, p.elbow_radius)
               : x < wrist ? smooth_between(x, elbow, wrist, p.elbow_radius, p.wrist_radius)
                           : smooth_between(x, wrist, length, p.wrist_radius, p.hand_radius);
    double ry = r, rz = r * p.ellipticity;
    if (x > wrist) rz *= smooth_between(x, wrist, length, 1.0, 0.75);  // a flatter hand
    const double s = std::sin(theta);
    if (x > biceps_x0 && x < biceps_x1 && s > 0.0) {
      const double bump = std::sin(M_PI * (x - biceps_x0) / (biceps_x1 - biceps_x0));
      ry += p.biceps_height * bump * bump * s * s;
    }
    return Eigen::Vector2d(ry * s, rz * std::cos(theta));
  };
  spec.bones = {Bone{"upper_arm", -1, Affine::Identity()},
                Bone{"forearm", 0, Affine(Eigen::Translation3d(p.upper_length, 0, 0))},
                Bone{"hand", 1, Affine(Eigen::Translation3d(p.forearm_length, 0, 0))}};
  spec.joints = {{"elbow", 0, 1, elbow, p.elbow_blend_half_width, p.elbow_radius},
                 {"wrist", 1, 2, wrist, p.wrist_blend_half_width, p.wrist_radius}};
  if (elbow + p.elbow_blend_half_width >= wrist - p.wrist_blend_half_width)
    throw InputError("arm: the elbow and wrist blend zones overlap");
  spec.layout = p.layout;
  spec.biceps_x0 = biceps_x0;
  spec.biceps_x1 = std::min(biceps_x1, elbow - p.elbow_blend_half_width);
  spec.biceps_half_angle = M_PI / 4.0;
  spec.limb_radius = p.elbow_radius;

  Scene scene;
  scene.name = "arm";
  scene.rig = detail::build_limb_rig(spec);
  const auto bends = angle_sweep(p.bend_first_deg, p.bend_last_deg, p.bend_step_deg);
  const auto twists = angle_sweep(p.twist_first_deg, p.twist_last_deg, p.twist_step_deg);
  const Skeleton& sk = scene.rig.skeleton;
  scene.animations.push_back(rotation_sweep("bend", sk, 1, Vec3::UnitZ(), bends));
  scene.animations.push_back(rotation_sweep("twist", sk, 2, Vec3::UnitX(), twists));
  // bend+twist: both sweeps advance together over as many frames as the longer one.
  Animation both{"bend+twist", {}};
  const std::size_t frames = std::max(bends.size(), twists.size());
  for (std::size_t k = 0; k < frames; ++k) {
    const double t = frames > 1 ? static_cast<double>(k) / (frames - 1) : 0.0;
    const double bend = p.bend_first_deg + t * (p.bend_last_deg - p.bend_first_deg);
    const double twist = p.twist_first_deg + t * (p.twist_last_deg - p.twist_first_deg);
    Frame f;
    f.angle_deg = bend;
    f.pose = Pose::identity(sk.bone_count());
    f.pose.local[1] = Affine(Eigen::AngleAxisd(bend * M_PI / 180.0, Vec3::UnitZ()));
    f.pose.local[2] = Affine(Eigen::AngleAxisd(twist * M_PI / 180.0, Vec3::UnitX()));
    both.frames.push_back(std::move(f));
  }
  scene.animations.push_back(std::move(both));
  return scene;
}

}  // namespace ccm
