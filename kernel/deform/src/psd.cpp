#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <ccm/core/errors.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/deform/psd.hpp>
#include <cmath>
#include <numeric>

namespace ccm {
namespace {

std::vector<std::uint32_t> all_vertices(const Rig& rig) {
  validate_rig(rig);  // before anything indexes the mesh
  std::vector<std::uint32_t> v(rig.bind_mesh.vertex_count());
  std::iota(v.begin(), v.end(), 0u);
  return v;
}

double checked_width_rad(const PsdParams& params) {
  if (!(params.rbf_width_deg > 0.0) || !std::isfinite(params.rbf_width_deg))
    throw InputError(
        fmt::format("psd: rbf_width_deg {} must be positive and finite", params.rbf_width_deg));
  return params.rbf_width_deg * M_PI / 180.0;
}

}  // namespace

PoseSpaceDeformation::PoseSpaceDeformation(const Rig& rig, std::vector<ShapeSample> samples,
                                           const PsdParams& params)
    : rig_(rig),
      samples_(rig, all_vertices(rig), samples, checked_width_rad(params), "psd", warnings_) {
  row_of_vertex_.assign(rig.bind_mesh.vertex_count(), kNoRow);
  const auto& displaced = samples_.vertices();
  for (std::size_t row = 0; row < displaced.size(); ++row)
    row_of_vertex_[displaced[row]] = static_cast<std::uint32_t>(row);
}

void PoseSpaceDeformation::deform(const Pose& pose, std::span<Vec3> out) const {
  const std::size_t n = rig_.bind_mesh.vertex_count();
  if (out.size() != n)
    throw InputError(fmt::format("psd: output has {} positions, mesh has {}", out.size(), n));
  const std::vector<Mat34> skinning = rig_.skeleton.skinning_matrices(pose);
  const std::vector<double> blend = samples_.blend_weights(pose);
  const Vec3* bind = rig_.bind_mesh.positions.data();
  const SkinWeights& weights = rig_.weights;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      // Vertices without a sample displacement are plain LBS (eq. 4 with d = 0).
      if (row_of_vertex_[v] == kNoRow) {
        out[v] = LinearBlendSkinning::skin_point(weights.of(v), skinning.data(), bind[v]);
        continue;
      }
      const Mat34 m = LinearBlendSkinning::blended_matrix(weights.of(v), skinning);
      const Vec3 rest = bind[v] + samples_.displacement(row_of_vertex_[v], blend);
      out[v] = m.leftCols<3>() * rest + m.col(3);
    }
  });
}

double PoseSpaceDeformation::bytes_per_vertex() const {
  const double n = static_cast<double>(rig_.bind_mesh.vertex_count());
  const double influences = static_cast<double>(rig_.weights.influences().size());
  const double displaced = static_cast<double>(samples_.vertices().size());
  return 2.0 * sizeof(Vec3) + sizeof(std::uint32_t) + influences / n * sizeof(Influence) +
         sizeof(std::uint32_t) + displaced / n * samples_.bytes_per_displaced_vertex();
}

}  // namespace ccm
