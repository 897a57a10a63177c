#include <gtest/gtest.h>

#include <ccm/deform/lbs.hpp>
#include <cmath>

#include "rig_fixtures.hpp"

namespace ccm {
namespace {

TEST(LinearBlendSkinning, TwistCollapsesTheJointRingToCosHalfAngle) {
  const double r = 0.5;
  const Rig rig = testing::joint_ring_rig(1.0, r);
  const LinearBlendSkinning lbs(rig);
  for (const double deg : {30.0, 90.0, 150.0, 180.0}) {
    const double theta = deg * M_PI / 180.0;
    Pose pose = Pose::identity(2);
    pose.local[1] = Affine(Eigen::AngleAxisd(theta, Vec3::UnitX()));
    std::vector<Vec3> out(3);
    lbs.deform(pose, out);
    for (const Vec3& p : out)
      EXPECT_NEAR(std::hypot(p.y(), p.z()), r * std::abs(std::cos(theta / 2)), 1e-6) << deg;
  }
}

}  // namespace
}  // namespace ccm
