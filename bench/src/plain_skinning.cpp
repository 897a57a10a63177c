#include "plain_skinning.hpp"

#include <Eigen/Geometry>

namespace ccm::bench {

std::vector<Vec3> plain_linear_blend_skinning(const Rig& rig, const Pose& pose) {
  std::vector<Vec3> out(rig.bind_mesh.vertex_count());
  plain_linear_blend_skinning(rig, pose, out);
  return out;
}

void plain_linear_blend_skinning(const Rig& rig, const Pose& pose, std::span<Vec3> out) {
  const std::vector<Mat34> skinning = rig.skeleton.skinning_matrices(pose);
  const std::vector<Vec3>& bind = rig.bind_mesh.positions;
  for (std::size_t v = 0; v < bind.size(); ++v) {
    out[v].setZero();
    for (const Influence& influence : rig.weights.of(v)) {
      const Mat34& s = skinning[influence.bone];
      out[v] += influence.weight * (s.leftCols<3>() * bind[v] + s.col(3));
    }
  }
}

std::vector<Vec3> plain_dual_quaternion_skinning(const Rig& rig, const Pose& pose) {
  // Kavan et al. 2007 from the textbook, with Eigen's quaternions and none of the kernel's
  // DQS code: a bone's rigid motion (R, t) is the pair q = quat(R), d = (0, t) q / 2; a vertex
  // blends the pairs, each sign-aligned with its first influence's q, divides both by |q|,
  // and moves by the rotation of q and the translation 2 d conj(q).
  struct Pair {
    Eigen::Quaterniond real, dual;
  };
  const std::vector<Mat34> skinning = rig.skeleton.skinning_matrices(pose);
  std::vector<Pair> bones;
  for (const Mat34& s : skinning) {
    const Eigen::Quaterniond q(Eigen::Matrix3d(s.leftCols<3>()));
    const Eigen::Quaterniond t(0.0, s(0, 3), s(1, 3), s(2, 3));
    Eigen::Quaterniond d = t * q;
    d.coeffs() *= 0.5;
    bones.push_back({q, d});
  }
  const std::vector<Vec3>& bind = rig.bind_mesh.positions;
  std::vector<Vec3> out(bind.size());
  for (std::size_t v = 0; v < bind.size(); ++v) {
    const auto influences = rig.weights.of(v);
    const Eigen::Quaterniond& pivot = bones[influences[0].bone].real;
    Eigen::Vector4d real = Eigen::Vector4d::Zero(), dual = Eigen::Vector4d::Zero();
    for (const Influence& influence : influences) {
      const Pair& b = bones[influence.bone];
      const double w = b.real.dot(pivot) < 0.0 ? -influence.weight : influence.weight;
      real += w * b.real.coeffs();
      dual += w * b.dual.coeffs();
    }
    const double norm = real.norm();
    const Eigen::Quaterniond q(Eigen::Vector4d(real / norm));
    const Eigen::Quaterniond d(Eigen::Vector4d(dual / norm));
    const Eigen::Quaterniond t = d * q.conjugate();
    out[v] = q.toRotationMatrix() * bind[v] + 2.0 * t.vec();
  }
  return out;
}

}  // namespace ccm::bench
