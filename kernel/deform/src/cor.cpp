#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <ccm/deform/cor.hpp>
#include <ccm/deform/dual_quaternion.hpp>
#include <ccm/deform/lbs.hpp>

namespace ccm {

CenterOfRotationSkinning::CenterOfRotationSkinning(const Rig& rig, const CorParams& params)
    : Deformer(rig), centers_(compute_cor_centers(rig.bind_mesh, rig.weights, params)) {
  if (centers_.rows_without_similar > 0)
    warnings_.add("cor_no_similar_triangle",
                  fmt::format("cor: {} distinct weight rows have no similar triangle; their "
                              "vertices are skinned by LBS",
                              centers_.rows_without_similar));
}

void CenterOfRotationSkinning::deform_frame(const FrameInputs& frame, std::span<Vec3> out) const {
  const Mat34* skinning = frame.skinning.data();
  // Each bone's unit rotation quaternion (w, x, y, z), of the rotation of S_j.
  std::vector<Eigen::Vector4d> rotations(frame.skinning.size());
  for (std::size_t j = 0; j < frame.skinning.size(); ++j)
    rotations[j] = DualQuaternion::from_rigid(frame.skinning[j]).real;
  const Vec3* bind = rig_.bind_mesh.positions.data();
  const Vec3* center = centers_.centers.data();
  const SkinWeights& weights = rig_.weights;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, out.size(), kVertexGrain), [&](const auto& range) {
        for (std::size_t v = range.begin(); v != range.end(); ++v) {
          const std::span<const Influence> influences = weights.of(v);
          if (influences.size() == 1) {
            const Mat34& m = skinning[influences[0].bone];
            out[v] = m.leftCols<3>() * bind[v] + m.col(3);
            continue;
          }
          // q = sum_j s_j w_j q_j, s_j = -1 where q_j is in the other hemisphere than the
          // first influence's quaternion.
          const Eigen::Vector4d& first = rotations[influences[0].bone];
          Eigen::Vector4d q = influences[0].weight * first;
          for (std::size_t k = 1; k < influences.size(); ++k) {
            const Eigen::Vector4d& r = rotations[influences[k].bone];
            q += (r.dot(first) < 0.0 ? -influences[k].weight : influences[k].weight) * r;
          }
          q /= q.norm();
          // R(q) d = d + 2 qv x (qv x d + q0 d).
          const Vec3 d = bind[v] - center[v];
          const Vec3 qv = q.tail<3>();
          const Vec3 rotated = d + 2.0 * qv.cross(qv.cross(d) + q[0] * d);
          out[v] = rotated + LinearBlendSkinning::skin_point(influences, skinning, center[v]);
        }
      });
}

double CenterOfRotationSkinning::bytes_per_vertex() const {
  // A plain skinning pass, plus the centre the multi-influence vertices read.
  const double n = static_cast<double>(rig_.bind_mesh.vertex_count());
  return skinning_bytes_per_vertex() +
         static_cast<double>(centers_.multi_influence_vertices) / n * sizeof(Vec3);
}

}  // namespace ccm
