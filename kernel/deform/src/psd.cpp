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
  // The rig is validated (Deformer's constructor) before anything indexes the mesh.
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
    : Deformer(rig),
      samples_(rig, all_vertices(rig), samples, checked_width_rad(params), "psd", warnings_) {
  row_of_vertex_.assign(rig.bind_mesh.vertex_count(), kNoRow);
  const auto& displaced = samples_.vertices();
  for (std::size_t row = 0; row < displaced.size(); ++row)
    row_of_vertex_[displaced[row]] = static_cast<std::uint32_t>(row);
}

void PoseSpaceDeformation::deform_frame(const FrameInputs& frame, std::span<Vec3> out) const {
  const std::span<const Mat34> skinning = frame.skinning;
  const std::vector<double> blend = samples_.blend_weights(frame.pose);
  const Vec3* bind = rig_.bind_mesh.positions.data();
  const SkinWeights& weights = rig_.weights;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, out.size(), kVertexGrain), [&](const auto& range) {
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
  const double displaced = static_cast<double>(samples_.vertices().size());
  return skinning_bytes_per_vertex() + sizeof(std::uint32_t) +
         displaced / n * samples_.bytes_per_displaced_vertex();
}

}  // namespace ccm
