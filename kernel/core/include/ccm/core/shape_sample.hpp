#pragma once
// A sculpted or reference shape of the WHOLE mesh at a pose: the sample pair <X, S> of PSD
// (Lewis et al. 2000) and of CCM's sample clusters, which read only their own vertices.
#include <ccm/core/geometry_types.hpp>
#include <ccm/core/skeleton.hpp>
#include <vector>

namespace ccm {

struct ShapeSample {
  Pose pose;
  std::vector<Vec3> positions;  // one per bind-mesh vertex, in world space at `pose`
};

}  // namespace ccm
