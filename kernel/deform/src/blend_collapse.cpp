#include <algorithm>
#include <ccm/deform/blend_collapse.hpp>
#include <cmath>

namespace ccm {

double blend_collapse(std::span<const Influence> influences, std::span<const Mat34> skinning) {
  if (influences.empty()) return 0.0;
  Eigen::Matrix3d blended = Eigen::Matrix3d::Zero();
  double blended_det = 0.0;
  for (const Influence& in : influences) {
    const auto a = skinning[in.bone].leftCols<3>();
    blended += in.weight * a;
    blended_det += in.weight * a.determinant();
  }
  if (!(blended_det > 0.0)) return 1.0;
  const double kept = blended.determinant() / blended_det;
  // Rounding makes a rigid blend's ratio 1 +- 1e-16: that is no collapse, not a tiny one.
  if (!(kept < 1.0 - 1e-12)) return 0.0;
  return 1.0 - std::sqrt(std::max(kept, 0.0));
}

}  // namespace ccm
