#pragma once
// Unit dual quaternions for rigid transforms (Kavan et al. 2007): q = real + eps dual.
#include <ccm/kernel/geometry_types.hpp>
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

// Blends with the hemisphere check against `pivot` (the first influence's real part) and
// normalises by the real part's norm: the DQS rule. Throws std::invalid_argument when the
// spans are empty or differ in size, or the weights blend to a zero rotation (all zero).
DualQuaternion blend_dual_quaternions(std::span<const DualQuaternion> dqs,
                                      std::span<const double> weights);

}  // namespace ccm
