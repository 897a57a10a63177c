// The procedural cluster's driver: the bend angle at a joint and the bulge it gives.
#include <gtest/gtest.h>

#include <ccm/deform/procedural_bulge.hpp>
#include <cmath>

namespace ccm {
namespace {

Mat34 matrix(const Eigen::Matrix3d& linear, const Vec3& translation = Vec3::Zero()) {
  Mat34 m;
  m.leftCols<3>() = linear;
  m.col(3) = translation;
  return m;
}

TEST(JointBendAngle, IsTheRelativeRotationOfChildAndParent) {
  Joint joint;
  joint.parent_bone = 0;
  joint.child_bone = 1;
  const Eigen::Matrix3d parent =
      Eigen::AngleAxisd(0.8, Vec3(1, 2, 0.5).normalized()).toRotationMatrix();
  for (const double deg : {0.0, 30.0, 90.0, 150.0}) {
    const Eigen::Matrix3d bend =
        Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitZ()).toRotationMatrix();
    const std::vector<Mat34> skinning{matrix(parent, Vec3(1, 0, 0)), matrix(parent * bend)};
    EXPECT_NEAR(joint_bend_angle(joint, skinning) * 180.0 / M_PI, deg, 1e-6);
  }
}

TEST(JointBendAngle, IgnoresTheScaleOfAScaledBone) {
  // An imported clip may scale a bone; its bend is still the angle of its rotation (before,
  // the quaternion of 2 x Rz(90) read as about 106 degrees and the bulge overshot).
  Joint joint;
  joint.parent_bone = 0;
  joint.child_bone = 1;
  for (const double scale : {2.0, 0.5}) {
    const Eigen::Matrix3d bend = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
    const std::vector<Mat34> skinning{matrix(Eigen::Matrix3d::Identity()),
                                      matrix(scale * bend, Vec3(0, 1, 0))};
    EXPECT_NEAR(joint_bend_angle(joint, skinning) * 180.0 / M_PI, 90.0, 1e-6) << scale;
  }
}

TEST(ProceduralBulge, GrowsSmoothlyFromZeroToTheAmplitude) {
  const ProceduralBulge bulge{0.2, M_PI / 2};
  EXPECT_EQ(bulge.push(0.0), 0.0);
  EXPECT_NEAR(bulge.push(M_PI / 4), 0.1, 1e-12);
  EXPECT_NEAR(bulge.push(M_PI / 2), 0.2, 1e-12);
  EXPECT_NEAR(bulge.push(M_PI), 0.2, 1e-12);
}

}  // namespace
}  // namespace ccm
