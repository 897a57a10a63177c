#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/core/skeleton.hpp>

namespace ccm {

Pose Pose::identity(std::size_t bone_count) {
  return Pose{std::vector<Affine>(bone_count, Affine::Identity())};
}

Skeleton::Skeleton(std::vector<Bone> bones) : bones_(std::move(bones)) {
  world_bind_.resize(bones_.size());
  inverse_world_bind_.resize(bones_.size());
  for (std::size_t i = 0; i < bones_.size(); ++i) {
    const int p = bones_[i].parent;
    if (p >= static_cast<int>(i) || p < -1)
      throw SkeletonError(fmt::format("bone {} ('{}'): parent {} must be -1 or a lower index", i,
                                      bones_[i].name, p));
    if (!bones_[i].local_bind.matrix().allFinite())
      throw SkeletonError(
          fmt::format("bone {} ('{}'): non-finite bind transform", i, bones_[i].name));
    world_bind_[i] = p < 0 ? bones_[i].local_bind : world_bind_[p] * bones_[i].local_bind;
    if (std::abs(world_bind_[i].linear().determinant()) < 1e-12)
      throw SkeletonError(
          fmt::format("bone {} ('{}'): singular bind transform", i, bones_[i].name));
    inverse_world_bind_[i] = world_bind_[i].inverse();
  }
}

int Skeleton::find(const std::string& name) const {
  for (std::size_t i = 0; i < bones_.size(); ++i)
    if (bones_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<Affine> Skeleton::world_pose(const Pose& pose) const {
  if (pose.local.size() != bones_.size())
    throw SkeletonError(fmt::format("pose has {} bone transforms, skeleton has {} bones",
                                    pose.local.size(), bones_.size()));
  std::vector<Affine> world(bones_.size());
  for (std::size_t i = 0; i < bones_.size(); ++i) {
    // One check per bone per frame: a NaN key in an imported clip would otherwise turn every
    // vertex it influences into NaN without a word.
    if (!pose.local[i].matrix().allFinite())
      throw SkeletonError(
          fmt::format("pose: bone {} ('{}') has a non-finite transform", i, bones_[i].name));
    const Affine local = bones_[i].local_bind * pose.local[i];
    const int p = bones_[i].parent;
    world[i] = p < 0 ? local : world[p] * local;
  }
  return world;
}

std::vector<Mat34> Skeleton::skinning_matrices(const Pose& pose) const {
  const auto world = world_pose(pose);
  std::vector<Mat34> out(bones_.size());
  for (std::size_t i = 0; i < bones_.size(); ++i)
    out[i] = (world[i] * inverse_world_bind_[i]).matrix().topRows<3>();
  return out;
}

}  // namespace ccm
