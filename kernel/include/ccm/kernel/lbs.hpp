#pragma once
// Linear Blend Skinning (paper eq. 2): v' = sum_i w_i S_i v.
#include <ccm/kernel/deformer.hpp>
#include <vector>

namespace ccm {

class LinearBlendSkinning final : public Deformer {
 public:
  // Keeps a reference to `rig`, which must outlive the deformer.
  explicit LinearBlendSkinning(const Rig& rig);
  std::string_view name() const override { return "lbs"; }
  void deform(const Pose& pose, std::span<Vec3> out) const override;
  double bytes_per_vertex() const override;

  // The blended matrix M(theta) = sum_i w_i S_i of one vertex, for methods built on LBS.
  static Mat34 blended_matrix(std::span<const Influence> influences,
                              std::span<const Mat34> skinning);

 private:
  const Rig& rig_;
};

}  // namespace ccm
