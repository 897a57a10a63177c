#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/deform/dual_quaternion.hpp>

namespace ccm {
namespace {

// Quaternion product of (w, x, y, z) 4-vectors.
Eigen::Vector4d quat_mul(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const Vec3 av = a.tail<3>(), bv = b.tail<3>();
  Eigen::Vector4d r;
  r[0] = a[0] * b[0] - av.dot(bv);
  r.tail<3>() = a[0] * bv + b[0] * av + av.cross(bv);
  return r;
}

}  // namespace

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& linear) {
  // Rotations (every generated pose, and imported ones up to float rounding) pass as they
  // are; only a scaled or sheared matrix pays for the polar decomposition.
  const bool orthonormal =
      (linear.transpose() * linear - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
      linear.determinant() > 0.0;
  if (orthonormal) return linear;
  Affine a = Affine::Identity();
  a.linear() = linear;
  return a.rotation();
}

DualQuaternion DualQuaternion::from_rigid(const Mat34& m) {
  // Eigen's matrix-to-quaternion formula assumes a rotation: on 2 x Rz(90) it gives about
  // 106 degrees. Take the rotation of the polar decomposition first.
  const Quat q(nearest_rotation(m.leftCols<3>()));
  DualQuaternion dq;
  dq.real = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()).normalized();
  Eigen::Vector4d t(0.0, m(0, 3), m(1, 3), m(2, 3));
  dq.dual = 0.5 * quat_mul(t, dq.real);
  return dq;
}

Mat34 DualQuaternion::to_matrix() const {
  Mat34 m;
  const Quat q(real[0], real[1], real[2], real[3]);
  m.leftCols<3>() = q.toRotationMatrix();
  m.col(3) = transform(Vec3::Zero());
  return m;
}

DualQuaternion blend_dual_quaternions(std::span<const DualQuaternion> dqs,
                                      std::span<const double> weights) {
  if (dqs.empty() || dqs.size() != weights.size())
    throw LogicError(fmt::format(
        "blend_dual_quaternions: {} dual quaternions and {} weights (need the same, at least one)",
        dqs.size(), weights.size()));
  DualQuaternionBlend b = DualQuaternionBlend::aligned_sum(
      dqs.size(), [&](std::size_t k) -> const DualQuaternion& { return dqs[k]; },
      [&](std::size_t k) { return weights[k]; });
  // Zero only when the weights are (the pivot's own term keeps the real part off zero).
  if (!(b.real_norm() > 0.0))
    throw LogicError("blend_dual_quaternions: the weights blend to a zero rotation");
  b.normalise();
  return b.to_dual_quaternion();
}

}  // namespace ccm
