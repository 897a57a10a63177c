#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <ccm/deform/dqs.hpp>

namespace ccm {

DualQuaternionSkinning::DualQuaternionSkinning(const Rig& rig) : Deformer(rig) {}

std::vector<DualQuaternion> DualQuaternionSkinning::bone_dual_quaternions(
    std::span<const Mat34> skinning) {
  std::vector<DualQuaternion> out(skinning.size());
  for (std::size_t i = 0; i < skinning.size(); ++i)
    out[i] = DualQuaternion::from_rigid(skinning[i]);
  return out;
}

void DualQuaternionSkinning::deform_frame(const FrameInputs& frame, std::span<Vec3> out) const {
  const auto bones = bone_dual_quaternions(frame.skinning);
  const Vec3* bind = rig_.bind_mesh.positions.data();
  const SkinWeights& weights = rig_.weights;
  // A vertex with one influence is moved rigidly by its bone: the bone's dual quaternion as a
  // matrix, formed once per frame, costs 9 multiply-adds instead of a blend, a normalisation
  // and a dual-quaternion transform. Away from the joints that is most of the mesh.
  std::vector<Mat34> rigid(bones.size());
  for (std::size_t i = 0; i < bones.size(); ++i) rigid[i] = bones[i].to_matrix();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), kVertexGrain),
                    [&](const auto& range) {
                      for (std::size_t v = range.begin(); v != range.end(); ++v) {
                        const std::span<const Influence> influences = weights.of(v);
                        if (influences.size() == 1) {
                          const Mat34& m = rigid[influences[0].bone];
                          out[v] = m.leftCols<3>() * bind[v] + m.col(3);
                        } else {
                          out[v] = skin_point(influences, bones.data(), bind[v]);
                        }
                      }
                    });
}

double DualQuaternionSkinning::bytes_per_vertex() const {
  return skinning_bytes_per_vertex();
}

}  // namespace ccm
