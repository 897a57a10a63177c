#pragma once
// Pose Space Deformation (Lewis et al. 2000, paper ref. 8) as DESIGN.md section 3 sets it:
//   v' = M(theta) (v0 + sum_k r_k(theta) d_k(v)),  d_k(v) = M(theta_k)^-1 x_k(v) - v0
// with Gaussian RBF weights r_k in pose space (pose_space.hpp) and the rest pose as a zero
// sample, so the bind mesh is reproduced at rest and every sample at its own pose.
#include <ccm/core/shape_sample.hpp>
#include <ccm/deform/deformer.hpp>
#include <ccm/deform/pose_space_samples.hpp>
#include <cstdint>
#include <vector>

namespace ccm {

struct PsdParams {
  // Gaussian width in pose space, as a rotation angle: 45 degrees keeps samples 45 degrees
  // apart well separated (kernel entries e^-0.5) without flat spots between them.
  double rbf_width_deg = 45.0;
};

class PoseSpaceDeformation final : public Deformer {
 public:
  // Keeps a reference to `rig`. Throws InputError for bad samples (see PoseSpaceSamples).
  PoseSpaceDeformation(const Rig& rig, std::vector<ShapeSample> samples,
                       const PsdParams& params = {});
  std::string_view name() const override { return "psd"; }
  double bytes_per_vertex() const override;

  // Vertices whose sample displacement is non-zero: what a user must sculpt.
  std::size_t sample_vertices() const { return samples_.vertices().size(); }
  std::size_t sample_count() const { return samples_.sample_count(); }

 private:
  static constexpr std::uint32_t kNoRow = 0xffffffffu;
  void deform_frame(const FrameInputs& frame, std::span<Vec3> out) const override;
  PoseSpaceSamples samples_;
  std::vector<std::uint32_t> row_of_vertex_;  // displacement row, or kNoRow
};

}  // namespace ccm
