#pragma once
// Linear Blend Skinning (paper eq. 2): v' = sum_i w_i S_i v.
#include <ccm/deform/deformer.hpp>
#include <vector>

namespace ccm {

class LinearBlendSkinning final : public Deformer {
 public:
  // Keeps a reference to `rig`, which must outlive the deformer.
  explicit LinearBlendSkinning(const Rig& rig);
  std::string_view name() const override { return "lbs"; }
  double bytes_per_vertex() const override;

  // The blended matrix M(theta) = sum_i w_i S_i of one vertex, for methods built on LBS.
  static Mat34 blended_matrix(std::span<const Influence> influences,
                              std::span<const Mat34> skinning);

  // sum_i w_i S_i p by transforming the point with each influence and blending the results:
  // the same sum as blended_matrix(...) * p, but inline and without forming the 3x4 matrix
  // (12 instead of 24 multiply-adds for two influences). The hot loop of every LBS pass:
  // forced inline, since GCC otherwise calls it once per vertex and returns through memory.
  [[gnu::always_inline]] static inline Vec3 skin_point(std::span<const Influence> influences,
                                                       const Mat34* skinning, const Vec3& p) {
    const Influence* it = influences.data();
    const Influence* const end = it + influences.size();
    const Mat34& first = skinning[it->bone];
    // A vertex on one bone with weight 1 (most of a limb): 1 * x is x to the bit, so the
    // multiply is skipped and the result is the same.
    if (it + 1 == end && it->weight == 1.0) return first.leftCols<3>() * p + first.col(3);
    Vec3 sum = it->weight * (first.leftCols<3>() * p + first.col(3));
    for (++it; it != end; ++it) {
      const Mat34& m = skinning[it->bone];
      sum += it->weight * (m.leftCols<3>() * p + m.col(3));
    }
    return sum;
  }

 private:
  void deform_frame(const FrameInputs& frame, std::span<Vec3> out) const override;
};

}  // namespace ccm
