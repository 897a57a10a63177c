#pragma once
// Unit dual quaternions for rigid transforms (Kavan et al. 2007): q = real + eps dual.
#include <ccm/core/geometry_types.hpp>
#include <cmath>
#include <cstddef>
#include <span>

namespace ccm {

struct DualQuaternion {
  Eigen::Vector4d real{1, 0, 0, 0};  // (w, x, y, z) of the rotation
  Eigen::Vector4d dual{0, 0, 0, 0};  // 0.5 * translation (as pure quaternion) * real

  // The rigid part of `m`: the quaternion of nearest_rotation(m's linear part) and m's
  // translation, so a scaled matrix gives its rotation, not an error.
  static DualQuaternion from_rigid(const Mat34& m);
  // Applies a unit dual quaternion to a point (inline: DQS's per-vertex hot loop).
  Vec3 transform(const Vec3& p) const {
    const double r0 = real[0];
    const Vec3 rv = real.tail<3>();
    const double d0 = dual[0];
    const Vec3 dv = dual.tail<3>();
    const Vec3 rotated = p + 2.0 * rv.cross(rv.cross(p) + r0 * p);
    const Vec3 translation = 2.0 * (r0 * dv - d0 * rv + rv.cross(dv));
    return rotated + translation;
  }
  // The same rigid motion as a 3x4 matrix (for tests and for CCM's limb frames).
  Mat34 to_matrix() const;
};

// The rotation of the polar decomposition of `linear` (itself when it is already a rotation
// to 1e-6): what DQS and the procedural bulge take as a possibly scaled bone's rotation.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& linear);

// The DQS blend (Kavan et al. 2007), the only one in the kernel: DualQuaternionSkinning,
// CCM's limb frames and blend_dual_quaternions all use it.
//   b = sum_k s_k w_k q_k, then b / |real(b)| (normalise(); CCM's world-space offset frames
//   round the real part's division differently, normalise_rotation_by_division())
// Sign rule: s_k = -1 where real(q_k) . real(q_0) < 0, else +1, i.e. every quaternion is
// aligned with the FIRST influence's. q and -q are the same rigid motion but add up to
// different blends, and two quaternions from opposite hemispheres partly cancel; aligning
// with one of them puts all in its hemisphere. The first influence is the pivot because every
// vertex has one and its own term needs no test, so the result does not depend on the sign
// each bone's quaternion happened to get.
// In plain doubles, every operation in the order the Eigen form (real.dot, real.norm: lanes
// 0 + 2 and 1 + 3 first, as Eigen's packet reduction sums them) performs it, so the bits are
// those of that form; written out because GCC compiled the Eigen form through the stack.
struct DualQuaternionBlend {
  double r0 = 1.0, r1 = 0.0, r2 = 0.0, r3 = 0.0;  // real part (rotation)
  double d0 = 0.0, d1 = 0.0, d2 = 0.0, d3 = 0.0;  // dual part

  // The aligned sum, not normalised. Inline: the per-vertex hot loop of DQS and CCM.
  template <class Bone, class Weight>
  [[gnu::always_inline]] static inline DualQuaternionBlend aligned_sum(std::size_t count,
                                                                       const Bone& bone,
                                                                       const Weight& weight) {
    const double* f = bone(0).real.data();
    const double* fd = bone(0).dual.data();
    const double w0 = weight(0);
    DualQuaternionBlend b;
    b.r0 = w0 * f[0], b.r1 = w0 * f[1], b.r2 = w0 * f[2], b.r3 = w0 * f[3];
    b.d0 = w0 * fd[0], b.d1 = w0 * fd[1], b.d2 = w0 * fd[2], b.d3 = w0 * fd[3];
    for (std::size_t k = 1; k < count; ++k) {
      const double* q = bone(k).real.data();
      const double* qd = bone(k).dual.data();
      const double dot = (q[0] * f[0] + q[2] * f[2]) + (q[1] * f[1] + q[3] * f[3]);
      const double w = dot < 0.0 ? -weight(k) : weight(k);
      b.r0 = b.r0 + w * q[0], b.r1 = b.r1 + w * q[1], b.r2 = b.r2 + w * q[2];
      b.r3 = b.r3 + w * q[3];
      b.d0 = b.d0 + w * qd[0], b.d1 = b.d1 + w * qd[1], b.d2 = b.d2 + w * qd[2];
      b.d3 = b.d3 + w * qd[3];
    }
    return b;
  }
  double real_norm() const { return std::sqrt((r0 * r0 + r2 * r2) + (r1 * r1 + r3 * r3)); }
  // Divides both parts by real_norm() (as a multiplication by its inverse).
  [[gnu::always_inline]] void normalise() {
    const double inv = 1.0 / real_norm();
    r0 *= inv, r1 *= inv, r2 *= inv, r3 *= inv;
    d0 *= inv, d1 *= inv, d2 *= inv, d3 *= inv;
  }
  // The real part alone divided by real_norm(): the same blend rounded as CCM's
  // SplineFrame::kWorld offset frames were (a division, not a multiplication by the inverse;
  // tests/kernel/deformer_outputs_pinned.inc holds both roundings, so both are kept).
  [[gnu::always_inline]] void normalise_rotation_by_division() {
    const double norm = real_norm();
    r0 /= norm, r1 /= norm, r2 /= norm, r3 /= norm;
  }
  DualQuaternion to_dual_quaternion() const {
    DualQuaternion q;
    q.real = {r0, r1, r2, r3};
    q.dual = {d0, d1, d2, d3};
    return q;
  }
};

// The blend of `dqs` with `weights` (DualQuaternionBlend). Throws LogicError (a broken caller
// contract: weights reach it validated) when the spans are empty or differ in size, or the
// weights blend to a zero rotation (all zero).
DualQuaternion blend_dual_quaternions(std::span<const DualQuaternion> dqs,
                                      std::span<const double> weights);

}  // namespace ccm
