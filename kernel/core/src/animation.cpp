#include <fmt/format.h>

#include <ccm/core/animation.hpp>
#include <ccm/core/errors.hpp>
#include <cmath>

namespace ccm {

std::vector<double> angle_sweep(double first_deg, double last_deg, double step_deg) {
  if (!(step_deg > 0.0) || !std::isfinite(first_deg) || !std::isfinite(last_deg))
    throw InputError("angle sweep: step must be positive and bounds finite");
  std::vector<double> angles;
  // Integer stepping so that 0..150 by 10 gives exactly 0, 10, ..., 150.
  for (int k = 0;; ++k) {
    const double a = first_deg + k * step_deg;
    if (a > last_deg + 1e-9) break;
    angles.push_back(a);
  }
  if (angles.empty() || std::abs(angles.back() - last_deg) > 1e-9) angles.push_back(last_deg);
  return angles;
}

Animation rotation_sweep(const std::string& name, const Skeleton& skeleton, int bone,
                         const Vec3& axis, const std::vector<double>& angles_deg) {
  if (bone < 0 || static_cast<std::size_t>(bone) >= skeleton.bone_count())
    throw InputError(fmt::format("rotation sweep '{}': bone {} of a {}-bone skeleton", name, bone,
                                 skeleton.bone_count()));
  if (!(axis.norm() > 0.0) || !axis.allFinite())
    throw InputError(
        fmt::format("rotation sweep '{}': the axis must be finite and non-zero", name));
  for (std::size_t k = 0; k < angles_deg.size(); ++k)
    if (!std::isfinite(angles_deg[k]))
      throw InputError(fmt::format("rotation sweep '{}': frame {}: angle {} is not finite", name, k,
                                   angles_deg[k]));
  Animation anim{name, {}};
  for (const double a : angles_deg) {
    Frame f;
    f.angle_deg = a;
    f.pose = Pose::identity(skeleton.bone_count());
    f.pose.local[bone] = Affine(Eigen::AngleAxisd(a * M_PI / 180.0, axis.normalized()));
    anim.frames.push_back(std::move(f));
  }
  return anim;
}

}  // namespace ccm
