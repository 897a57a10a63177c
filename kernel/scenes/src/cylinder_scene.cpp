#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cmath>

#include "limb_tube.hpp"

namespace ccm {

Scene make_cylinder_scene(const CylinderParams& p) {
  if (!(p.radius > 0.0)) throw InputError("cylinder: radius must be positive");
  if (!(p.blend_half_width > 0.0 && p.blend_half_width < p.length / 2.0))
    throw InputError("cylinder: blend_half_width must be in (0, length / 2)");
  detail::LimbSpec spec;
  spec.name = "cylinder";
  spec.rings = p.rings;
  spec.segments = p.segments;
  spec.length = p.length;
  const double r = p.radius;
  spec.section = [r](double, double theta) {
    return Eigen::Vector2d(r * std::sin(theta), r * std::cos(theta));
  };
  const double half = p.length / 2.0;
  Bone upper{"upper", -1, Affine::Identity()};
  Bone lower{"lower", 0, Affine(Eigen::Translation3d(half, 0.0, 0.0))};
  spec.bones = {upper, lower};
  spec.joints = {{"elbow", 0, 1, half, p.blend_half_width, r}};
  spec.layout = p.layout;
  // The biceps sits on the middle of the upper bone, clear of the blend zone.
  spec.biceps_x0 = 0.2 * half;
  spec.biceps_x1 = std::max(spec.biceps_x0, half - p.blend_half_width - 0.1 * half);
  spec.biceps_half_angle = M_PI / 4.0;
  spec.limb_radius = r;

  Scene scene;
  scene.name = "cylinder";
  scene.rig = detail::build_limb_rig(spec);
  scene.animations.push_back(
      rotation_sweep("bend", scene.rig.skeleton, 1, Vec3::UnitZ(),
                     angle_sweep(p.bend_first_deg, p.bend_last_deg, p.bend_step_deg)));
  return scene;
}

}  // namespace ccm
