#include "plain_skinning.hpp"

#include <ccm/deform/dual_quaternion.hpp>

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
  const std::vector<Mat34> skinning = rig.skeleton.skinning_matrices(pose);
  std::vector<DualQuaternion> bones;
  for (const Mat34& s : skinning) bones.push_back(DualQuaternion::from_rigid(s));
  const std::vector<Vec3>& bind = rig.bind_mesh.positions;
  std::vector<Vec3> out(bind.size());
  std::vector<DualQuaternion> vertex_bones;
  std::vector<double> vertex_weights;
  for (std::size_t v = 0; v < bind.size(); ++v) {
    vertex_bones.clear();
    vertex_weights.clear();
    for (const Influence& influence : rig.weights.of(v)) {
      vertex_bones.push_back(bones[influence.bone]);
      vertex_weights.push_back(influence.weight);
    }
    const Mat34 m = blend_dual_quaternions(vertex_bones, vertex_weights).to_matrix();
    out[v] = m.leftCols<3>() * bind[v] + m.col(3);
  }
  return out;
}

}  // namespace ccm::bench
