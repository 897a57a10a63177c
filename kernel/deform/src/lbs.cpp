#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <ccm/deform/lbs.hpp>

namespace ccm {

LinearBlendSkinning::LinearBlendSkinning(const Rig& rig) : Deformer(rig) {}

Mat34 LinearBlendSkinning::blended_matrix(std::span<const Influence> influences,
                                          std::span<const Mat34> skinning) {
  Mat34 m = influences[0].weight * skinning[influences[0].bone];
  for (std::size_t k = 1; k < influences.size(); ++k)
    m += influences[k].weight * skinning[influences[k].bone];
  return m;
}

void LinearBlendSkinning::deform_frame(const FrameInputs& frame, std::span<Vec3> out) const {
  const Mat34* skinning = frame.skinning.data();
  const Vec3* bind = rig_.bind_mesh.positions.data();
  const SkinWeights& weights = rig_.weights;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), kVertexGrain),
                    [&](const auto& range) {
                      for (std::size_t v = range.begin(); v != range.end(); ++v) {
                        out[v] = skin_point(weights.of(v), skinning, bind[v]);
                      }
                    });
}

double LinearBlendSkinning::bytes_per_vertex() const {
  return skinning_bytes_per_vertex();
}

}  // namespace ccm
