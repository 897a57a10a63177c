// How far LBS collapses a vertex (blend_collapse.hpp), against the closed form of a hinge.
#include <gtest/gtest.h>

#include <ccm/deform/blend_collapse.hpp>
#include <cmath>
#include <vector>

namespace ccm {
namespace {

Mat34 rotation_about(const Vec3& axis, double rad, const Vec3& centre = Vec3::Zero()) {
  const Affine a = Eigen::Translation3d(centre) * Eigen::AngleAxisd(rad, axis.normalized()) *
                   Eigen::Translation3d(-centre);
  return a.matrix().topRows<3>();
}

TEST(BlendCollapse, AHingeLosesOneMinusTheBlendedChordOfItsRadius) {
  for (const double w : {0.5, 0.25, 0.9})
    for (const double deg : {10.0, 30.0, 90.0, 150.0}) {
      const double rad = deg * M_PI / 180.0;
      const std::vector<Mat34> skinning = {Mat34(Affine::Identity().matrix().topRows<3>()),
                                           rotation_about(Vec3::UnitZ(), rad, Vec3(1, 2, 0))};
      const std::vector<Influence> in = {{0, 1.0 - w}, {1, w}};
      // |1 - w + w e^(i theta)|: the singular value across the axis.
      const double kept = std::sqrt(1.0 - 2.0 * w * (1.0 - w) * (1.0 - std::cos(rad)));
      EXPECT_NEAR(blend_collapse(in, skinning), 1.0 - kept, 1e-12) << w << " " << deg;
      if (w == 0.5) {
        EXPECT_NEAR(blend_collapse(in, skinning), 1.0 - std::cos(rad / 2), 1e-12);
      }
    }
}

TEST(BlendCollapse, ATwistCollapsesLikeABendOfTheSameAngle) {
  const std::vector<Mat34> bend = {Mat34(Affine::Identity().matrix().topRows<3>()),
                                   rotation_about(Vec3::UnitZ(), 1.2)};
  const std::vector<Mat34> twist = {Mat34(Affine::Identity().matrix().topRows<3>()),
                                    rotation_about(Vec3::UnitX(), 1.2)};
  const std::vector<Influence> in = {{0, 0.5}, {1, 0.5}};
  EXPECT_NEAR(blend_collapse(in, bend), blend_collapse(in, twist), 1e-14);
}

TEST(BlendCollapse, RigidAndUniformlyScaledBlendsDoNotCollapse) {
  const Mat34 r = rotation_about(Vec3(1, 2, 3), 0.7, Vec3(4, 5, 6));
  const std::vector<Influence> both = {{0, 0.5}, {1, 0.5}}, one = {{1, 1.0}};
  // Two bones moved together, a single bone, and two bones scaled alike: no collapse, and
  // exactly 0 (a bind pose must give the bind positions to the bit).
  EXPECT_EQ(blend_collapse(both, std::vector<Mat34>{r, r}), 0.0);
  EXPECT_EQ(blend_collapse(one, std::vector<Mat34>{r, rotation_about(Vec3::UnitY(), 2.0)}), 0.0);
  Mat34 scaled = r;
  scaled.leftCols<3>() *= 2.0;
  EXPECT_EQ(blend_collapse(both, std::vector<Mat34>{scaled, scaled}), 0.0);
  EXPECT_EQ(blend_collapse({}, std::vector<Mat34>{r}), 0.0);
}

TEST(BlendCollapse, AFlatteningOrMirroringBlendIsAFullCollapse) {
  const std::vector<Mat34> half_turn = {Mat34(Affine::Identity().matrix().topRows<3>()),
                                        rotation_about(Vec3::UnitZ(), M_PI)};
  const std::vector<Influence> in = {{0, 0.5}, {1, 0.5}};
  EXPECT_NEAR(blend_collapse(in, half_turn), 1.0, 1e-12);
  Mat34 mirror = Affine::Identity().matrix().topRows<3>();
  mirror(0, 0) = -1.0;
  EXPECT_EQ(blend_collapse(std::vector<Influence>{{0, 1.0}}, std::vector<Mat34>{mirror}), 1.0);
}

}  // namespace
}  // namespace ccm
