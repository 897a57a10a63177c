#pragma once
// A bone hierarchy with bind and pose transforms, exactly as DESIGN.md section 3:
//   world bind  B_i = B_p(i) L_i
//   world pose  W_i = W_p(i) L_i R_i
//   skinning    S_i = W_i B_i^-1       (identity in the bind pose)
#include <ccm/core/geometry_types.hpp>
#include <string>
#include <vector>

namespace ccm {

struct Bone {
  std::string name;
  int parent = -1;                         // -1 for a root; always < own index
  Affine local_bind = Affine::Identity();  // L_i, relative to the parent's frame
};

// R_i for every bone: the local pose transform applied after L_i. Generated animations
// only rotate; imported clips may also translate and scale.
struct Pose {
  std::vector<Affine> local;

  static Pose identity(std::size_t bone_count);
};

class Skeleton {
 public:
  Skeleton() = default;
  // Throws SkeletonError when a parent index is not smaller than its child's index.
  explicit Skeleton(std::vector<Bone> bones);

  std::size_t bone_count() const { return bones_.size(); }
  const std::vector<Bone>& bones() const { return bones_; }
  const Bone& bone(std::size_t i) const { return bones_[i]; }
  int find(const std::string& name) const;  // -1 when absent

  const std::vector<Affine>& world_bind() const { return world_bind_; }
  const std::vector<Affine>& inverse_world_bind() const { return inverse_world_bind_; }

  // W_i for a pose. Throws SkeletonError when the pose has the wrong bone count or a
  // non-finite transform (naming the bone).
  std::vector<Affine> world_pose(const Pose& pose) const;
  // S_i = W_i B_i^-1 as 3x4 blocks, the form every deformer consumes.
  std::vector<Mat34> skinning_matrices(const Pose& pose) const;

 private:
  std::vector<Bone> bones_;
  std::vector<Affine> world_bind_;
  std::vector<Affine> inverse_world_bind_;
};

}  // namespace ccm
