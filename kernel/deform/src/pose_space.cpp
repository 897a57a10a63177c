#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/deform/pose_space.hpp>

namespace ccm {

PoseSpace PoseSpace::for_vertices(const Rig& rig, std::span<const std::uint32_t> vertices) {
  const Skeleton& skeleton = rig.skeleton;
  std::vector<bool> used(skeleton.bone_count(), false);
  for (const std::uint32_t v : vertices)
    for (const Influence& inf : rig.weights.of(v)) used[inf.bone] = true;
  std::vector<int> bones;
  for (std::size_t i = 0; i < skeleton.bone_count(); ++i)
    if (used[i] && skeleton.bone(i).parent >= 0) bones.push_back(static_cast<int>(i));
  if (bones.empty())
    for (std::size_t i = 0; i < skeleton.bone_count(); ++i)
      if (skeleton.bone(i).parent >= 0) bones.push_back(static_cast<int>(i));
  return PoseSpace(std::move(bones));
}

Eigen::VectorXd PoseSpace::coordinates(const Pose& pose) const {
  Eigen::VectorXd x(dimension());
  for (std::size_t k = 0; k < bones_.size(); ++k) {
    const std::size_t bone = static_cast<std::size_t>(bones_[k]);
    if (bone >= pose.local.size())
      throw InputError(
          fmt::format("pose space: pose has {} bones, bone {} needed", pose.local.size(), bone));
    const Eigen::Matrix3d linear = pose.local[bone].linear();
    // Generated poses are pure rotations; only imported scaled ones pay for the polar
    // decomposition.
    const bool orthonormal =
        (linear.transpose() * linear - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
        linear.determinant() > 0.0;
    const Eigen::Matrix3d rotation = orthonormal ? linear : pose.local[bone].rotation();
    const Eigen::AngleAxisd aa(rotation);
    x.segment<3>(3 * k) = aa.angle() * aa.axis();
  }
  return x;
}

}  // namespace ccm
