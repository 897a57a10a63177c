// Direct Delta Mush's frame (ddm.hpp): Q = sum_j M_j Omega_ij, R nearest Q - q p^T, t = q - R p.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <ccm/deform/ddm.hpp>
#include <ccm/deform/dual_quaternion.hpp>
#include <ccm/deform/procrustes_rotation.hpp>

namespace ccm {

void DirectDeltaMush::deform_frame(const FrameInputs& frame, std::span<Vec3> out) const {
  const Mat34* skinning = frame.skinning.data();
  // Each bone's rotation quaternion: the blend of a vertex's bones is the rotation fit's
  // first guess (DQS's blend of the rotations, sign-aligned with the first entry's).
  std::vector<Quat> rotations(frame.skinning.size());
  for (std::size_t j = 0; j < frame.skinning.size(); ++j) {
    const Eigen::Vector4d r = DualQuaternion::from_rigid(frame.skinning[j]).real;
    rotations[j] = Quat(r[0], r[1], r[2], r[3]);
  }
  const Vec3* bind = rig_.bind_mesh.positions.data();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), kVertexGrain),
                    [&](const auto& range) {
                      for (std::size_t v = range.begin(); v != range.end(); ++v) {
                        const std::span<const OmegaEntry> entries = omega(v);
                        if (entries.empty()) {
                          const Mat34& m = skinning[rigid_bone_[v]];
                          out[v] = m.leftCols<3>() * bind[v] + m.col(3);
                          continue;
                        }
                        Eigen::Matrix3d q_block = Eigen::Matrix3d::Zero();
                        Vec3 q = Vec3::Zero(), p = Vec3::Zero();
                        const Quat& first = rotations[entries[0].bone];
                        Eigen::Vector4d guess = Eigen::Vector4d::Zero();
                        for (const OmegaEntry& e : entries) {
                          const Mat34& m = skinning[e.bone];
                          const Eigen::Matrix3d a = m.leftCols<3>();
                          const Vec3 t = m.col(3);
                          const Vec3 ep(e.p[0], e.p[1], e.p[2]);
                          Eigen::Matrix3d moment;
                          moment << e.moment[0], e.moment[1], e.moment[2], e.moment[1], e.moment[3],
                              e.moment[4], e.moment[2], e.moment[4], e.moment[5];
                          // M_j Omega_ij = [A P + t p^T, A p + t w].
                          q_block.noalias() += a * moment;
                          q_block.noalias() += t * ep.transpose();
                          q.noalias() += a * ep;
                          q += e.weight * t;
                          p += ep;
                          const Quat& r = rotations[e.bone];
                          const double sign = r.coeffs().dot(first.coeffs()) < 0.0 ? -1.0 : 1.0;
                          guess += sign * e.weight * r.coeffs();
                        }
                        const Eigen::Matrix3d c = q_block - q * p.transpose();
                        const Quat r = procrustes_rotation(c, Quat(guess));
                        // v' = R u + (q - R p) = R (u - p) + q.
                        out[v] = r * (bind[v] - p) + q;
                      }
                    });
}

double DirectDeltaMush::bytes_per_vertex() const {
  // Position in and out, the offset, and per vertex either its one bone or its Omega entries.
  const double n = static_cast<double>(offsets_.size() - 1);
  return 2.0 * sizeof(Vec3) + sizeof(std::uint32_t) + sizeof(std::uint32_t) +
         static_cast<double>(entries_.size()) * sizeof(OmegaEntry) / n;
}

}  // namespace ccm
