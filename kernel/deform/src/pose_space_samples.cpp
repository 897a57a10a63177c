#include <fmt/format.h>

#include <Eigen/LU>
#include <ccm/core/errors.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/deform/pose_space_samples.hpp>
#include <cmath>

namespace ccm {

PoseSpaceSamples::PoseSpaceSamples(const Rig& rig, std::span<const std::uint32_t> candidates,
                                   const std::vector<ShapeSample>& samples, double rbf_width_rad,
                                   const std::string& owner, WarningLog& warnings)
    : sample_count_(samples.size()), pose_space_(PoseSpace::for_vertices(rig, candidates)) {
  const std::size_t n = rig.bind_mesh.vertex_count();
  const std::size_t bones = rig.skeleton.bone_count();
  const std::size_t k_count = samples.size();
  for (std::size_t k = 0; k < k_count; ++k) {
    const ShapeSample& s = samples[k];
    if (s.pose.local.size() != bones)
      throw InputError(fmt::format("{}: sample {} has a pose of {} bones, rig '{}' has {}", owner,
                                   k, s.pose.local.size(), rig.name, bones));
    if (s.positions.size() != n)
      throw InputError(fmt::format("{}: sample {} has {} positions, rig '{}' has {} vertices",
                                   owner, k, s.positions.size(), rig.name, n));
    for (const std::uint32_t v : candidates)
      if (!s.positions[v].allFinite())
        throw InputError(fmt::format("{}: sample {} vertex {} is not finite", owner, k, v));
  }
  if (k_count == 0) return;

  // Pose-space centres: the rest pose first, then every sample.
  const std::size_t dim = pose_space_.dimension();
  Eigen::MatrixXd centres =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(dim), static_cast<Eigen::Index>(k_count + 1));
  for (std::size_t k = 0; k < k_count; ++k)
    centres.col(static_cast<Eigen::Index>(k + 1)) = pose_space_.coordinates(samples[k].pose);
  for (std::size_t a = 0; a <= k_count; ++a)
    for (std::size_t b = a + 1; b <= k_count; ++b)
      if ((centres.col(a) - centres.col(b)).norm() < 1e-9 * rbf_width_rad)
        throw InputError(
            a == 0 ? fmt::format("{}: sample {} is at the rest pose in pose space", owner, b - 1)
                   : fmt::format("{}: samples {} and {} have the same pose", owner, a - 1, b - 1));
  rbf_ = GaussianRbfInterpolator(std::move(centres), rbf_width_rad);

  std::vector<std::vector<Mat34>> skinning(k_count);
  for (std::size_t k = 0; k < k_count; ++k)
    skinning[k] = rig.skeleton.skinning_matrices(samples[k].pose);
  const double keep_above = 1e-9 * rig.limb_radius;
  std::vector<Vec3> row(k_count);
  for (const std::uint32_t v : candidates) {
    const Vec3& v0 = rig.bind_mesh.positions[v];
    bool displaced = false;
    for (std::size_t k = 0; k < k_count; ++k) {
      const Mat34 m = LinearBlendSkinning::blended_matrix(rig.weights.of(v), skinning[k]);
      const Eigen::Matrix3d a = m.leftCols<3>();
      Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
      if (!lu.isInvertible()) {
        warnings.add(owner + "_singular_blend",
                     fmt::format("vertex {} at sample {}: blended LBS matrix is singular", v, k));
        row[k] = Vec3::Zero();
        continue;
      }
      row[k] = lu.solve(samples[k].positions[v] - m.col(3)) - v0;
      if (row[k].norm() > keep_above) displaced = true;
    }
    if (!displaced) continue;
    vertices_.push_back(v);
    displacements_.insert(displacements_.end(), row.begin(), row.end());
  }
}

std::vector<double> PoseSpaceSamples::blend_weights(const Pose& pose) const {
  if (sample_count_ == 0) return {};
  const Eigen::VectorXd r = rbf_.weights(pose_space_.coordinates(pose));
  return std::vector<double>(r.data() + 1, r.data() + r.size());
}

}  // namespace ccm
