#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <ccm/core/errors.hpp>
#include <ccm/deform/lbs.hpp>

namespace ccm {

LinearBlendSkinning::LinearBlendSkinning(const Rig& rig) : rig_(rig) {
  validate_rig(rig);
}

Mat34 LinearBlendSkinning::blended_matrix(std::span<const Influence> influences,
                                          std::span<const Mat34> skinning) {
  Mat34 m = influences[0].weight * skinning[influences[0].bone];
  for (std::size_t k = 1; k < influences.size(); ++k)
    m += influences[k].weight * skinning[influences[k].bone];
  return m;
}

void LinearBlendSkinning::deform(const Pose& pose, std::span<Vec3> out) const {
  const std::size_t n = rig_.bind_mesh.vertex_count();
  if (out.size() != n)
    throw InputError(fmt::format("lbs: output has {} positions, mesh has {}", out.size(), n));
  const std::vector<Mat34> skinning = rig_.skeleton.skinning_matrices(pose);
  const Vec3* bind = rig_.bind_mesh.positions.data();
  const SkinWeights& weights = rig_.weights;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048), [&](const auto& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      out[v] = skin_point(weights.of(v), skinning.data(), bind[v]);
    }
  });
}

double LinearBlendSkinning::bytes_per_vertex() const {
  const double n = static_cast<double>(rig_.bind_mesh.vertex_count());
  const double influences = static_cast<double>(rig_.weights.influences().size());
  return 2.0 * sizeof(Vec3) + sizeof(std::uint32_t) + influences / n * sizeof(Influence);
}

}  // namespace ccm
