#pragma once
// Private to the CCM sources (ccm.cpp, ccm_bind.cpp, ccm_deform.cpp): the limb frames every
// pass of ControlClusterMethod places vertices in. (Its parallel loops take Deformer's
// kVertexGrain.)
#include <ccm/core/skin_weights.hpp>
#include <ccm/deform/dqs.hpp>
#include <cstddef>
#include <cstdint>
#include <span>

namespace ccm::detail {

// out[v] = bone's matrix applied to bind[v] for v in [first, last): LinearBlendSkinning::
// skin_point's expression for a vertex whose one influence has weight 1, so its bits. The
// matrix is copied so that the stores to out cannot alias it and it stays in registers.
inline void rigid_lbs(const Mat34& bone, const Vec3* bind, Vec3* out, std::uint32_t first,
                      std::uint32_t last) {
  const Mat34 m = bone;
  for (std::uint32_t v = first; v != last; ++v) out[v] = m.leftCols<3>() * bind[v] + m.col(3);
}

// A vertex's blended DQS transform (the kernel's one blend, DualQuaternionBlend): CCM's limb
// frame, so a free vertex whose chain passes through its bind position lands exactly where
// DQS puts it.
using RigidFrame = DualQuaternionSkinning::Frame;
inline RigidFrame blended_frame(std::span<const Influence> influences,
                                std::span<const DualQuaternion> bones) {
  return DualQuaternionSkinning::blended_frame(influences, bones.data());
}

// The rotation of the same blend, for SplineFrame::kWorld's offsets (no translation), rounded
// as those were recorded (DualQuaternionBlend::normalise_rotation_by_division). One
// influence: the bone's own rotation, as it is.
inline RigidFrame blended_rotation(std::span<const Influence> influences,
                                   std::span<const DualQuaternion> bones) {
  RigidFrame f;
  if (influences.size() == 1) {
    const Eigen::Vector4d& q = bones[influences[0].bone].real;
    f.r0 = q[0], f.r1 = q[1], f.r2 = q[2], f.r3 = q[3];
    return f;
  }
  DualQuaternionBlend b = DualQuaternionSkinning::aligned_sum(influences, bones.data());
  b.normalise_rotation_by_division();
  f.r0 = b.r0, f.r1 = b.r1, f.r2 = b.r2, f.r3 = b.r3;
  return f;
}

}  // namespace ccm::detail
