#include <algorithm>
#include <ccm/deform/dual_quaternion.hpp>
#include <ccm/deform/procedural_bulge.hpp>
#include <cmath>

namespace ccm {
namespace {

// The rotation of a possibly scaled matrix, the same one DQS takes.
Eigen::Matrix3d rotation_of(const Mat34& m) {
  return nearest_rotation(m.leftCols<3>());
}

}  // namespace

double joint_bend_angle(const Joint& joint, std::span<const Mat34> skinning) {
  const Eigen::Matrix3d child = rotation_of(skinning[static_cast<std::size_t>(joint.child_bone)]);
  const Eigen::Matrix3d parent =
      joint.parent_bone < 0 ? Eigen::Matrix3d::Identity()
                            : rotation_of(skinning[static_cast<std::size_t>(joint.parent_bone)]);
  const double c = std::clamp(((parent.transpose() * child).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

double ProceduralBulge::push(double bend_angle_rad) const {
  const double s = std::clamp(bend_angle_rad / full_angle_rad, 0.0, 1.0);
  return amplitude * s * s * (3.0 - 2.0 * s);
}

Eigen::Matrix3d normal_matrix(const Mat34& m) {
  const Vec3 a0 = m.col(0), a1 = m.col(1), a2 = m.col(2);
  Eigen::Matrix3d cofactor;
  cofactor.col(0) = a1.cross(a2);
  cofactor.col(1) = a2.cross(a0);
  cofactor.col(2) = a0.cross(a1);
  return cofactor;
}

Vec3 deformed_normal(const Eigen::Matrix3d& cofactor, const Vec3& bind_normal) {
  const Vec3 n = cofactor * bind_normal;
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

Vec3 deformed_normal(const Mat34& m, const Vec3& bind_normal) {
  return deformed_normal(normal_matrix(m), bind_normal);
}

}  // namespace ccm
