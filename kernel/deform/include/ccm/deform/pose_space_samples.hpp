#pragma once
// Sample pairs of Pose Space Deformation (Lewis et al. 2000; paper eq. 3-4) for a set of
// vertices: each vertex's rest-space displacement d_k = M(theta_k)^-1 x_k - v0 through the
// inverse of its blended LBS matrix, and the Gaussian RBF in pose space that blends them,
// with the rest pose as a sample of zero displacement. Shared by PSD (all vertices) and
// CCM's sample clusters (their vertices only).
#include <ccm/core/rig.hpp>
#include <ccm/core/shape_sample.hpp>
#include <ccm/core/warnings.hpp>
#include <ccm/deform/pose_space.hpp>
#include <ccm/deform/rbf_interpolator.hpp>
#include <span>
#include <string>
#include <vector>

namespace ccm {

class PoseSpaceSamples {
 public:
  PoseSpaceSamples() = default;
  // `candidates` are the vertices that may carry a displacement; only those with a non-zero
  // one (above 1e-9 limb radii) are kept. Throws InputError naming `owner`, the sample and
  // the vertex when a sample has the wrong size, bone count, a non-finite position, or a
  // pose that coincides with the rest pose or another sample in pose space. A vertex whose
  // blended matrix is singular at a sample pose gets a zero displacement and a counted
  // "<owner>_singular_blend" warning.
  PoseSpaceSamples(const Rig& rig, std::span<const std::uint32_t> candidates,
                   const std::vector<ShapeSample>& samples, double rbf_width_rad,
                   const std::string& owner, WarningLog& warnings);

  std::size_t sample_count() const { return sample_count_; }
  // The displaced vertices, ascending.
  const std::vector<std::uint32_t>& vertices() const { return vertices_; }
  const PoseSpace& pose_space() const { return pose_space_; }

  // r_k(theta) of the non-rest samples (the rest sample's weight multiplies zero).
  std::vector<double> blend_weights(const Pose& pose) const;
  // sum_k r_k d_k of vertices()[row].
  Vec3 displacement(std::size_t row, std::span<const double> blend) const {
    const Vec3* d = displacements_.data() + row * sample_count_;
    Vec3 sum = Vec3::Zero();
    for (std::size_t k = 0; k < sample_count_; ++k) sum += blend[k] * d[k];
    return sum;
  }
  // Bytes of displacement data per displaced vertex.
  double bytes_per_displaced_vertex() const {
    return static_cast<double>(sample_count_ * sizeof(Vec3) + sizeof(std::uint32_t));
  }

 private:
  std::size_t sample_count_ = 0;
  std::vector<std::uint32_t> vertices_;
  std::vector<Vec3> displacements_;  // row-major: vertex row, then sample
  PoseSpace pose_space_{{}};
  GaussianRbfInterpolator rbf_;
};

}  // namespace ccm
