#pragma once
// Dual Quaternion Skinning (Kavan et al. 2007): blend the bones' unit dual quaternions with
// sign alignment to the first influence, normalise, apply.
#include <ccm/kernel/deformer.hpp>
#include <ccm/kernel/dual_quaternion.hpp>
#include <vector>

namespace ccm {

class DualQuaternionSkinning final : public Deformer {
 public:
  explicit DualQuaternionSkinning(const Rig& rig);
  std::string_view name() const override { return "dqs"; }
  void deform(const Pose& pose, std::span<Vec3> out) const override;
  double bytes_per_vertex() const override;

  // The blended, normalised dual quaternion of one vertex (CCM uses it as a limb frame).
  static DualQuaternion blended(std::span<const Influence> influences,
                                std::span<const DualQuaternion> bones);
  static std::vector<DualQuaternion> bone_dual_quaternions(std::span<const Mat34> skinning);

 private:
  const Rig& rig_;
};

}  // namespace ccm
