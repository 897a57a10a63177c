// The comparison on the cylinder bend: LBS's elbow collapses further than CCM's.
// CCM's elbow sample is the ARAP reference at 90 degrees, as the reports build it.
#include <gtest/gtest.h>

#include <ccm/kernel/ccm.hpp>
#include <ccm/kernel/lbs.hpp>
#include <ccm/validators/arap_reference.hpp>
#include <ccm/validators/frame_validator.hpp>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

TEST(MethodComparison, LbsJointCollapsesBelowCcmAt120DegreesOnTheDefaultCylinder) {
  const Rig& rig = ccm::testing::default_cylinder().rig;
  const ArapReference arap(rig);
  ShapeSample elbow;
  elbow.pose = ccm::testing::bend_pose(rig, 90.0);
  elbow.positions = arap.solve(elbow.pose).positions;
  const ControlClusterMethod ccm(rig, CcmParams{}, {elbow});
  const LinearBlendSkinning lbs(rig);
  const FrameValidator validator(rig);
  const Pose pose = ccm::testing::bend_pose(rig, 120.0);
  const FrameMetrics with_lbs = validator.measure(pose, ccm::testing::deformed(lbs, rig, pose));
  const FrameMetrics with_ccm = validator.measure(pose, ccm::testing::deformed(ccm, rig, pose));
  ASSERT_TRUE(with_lbs.joint_min_distance_ratio.defined());
  ASSERT_TRUE(with_ccm.joint_min_distance_ratio.defined())
      << with_ccm.joint_min_distance_ratio.reason;
  std::cout << "[ METRICS  ] 120 deg joint_min_distance_ratio: lbs "
            << *with_lbs.joint_min_distance_ratio.value << ", ccm "
            << *with_ccm.joint_min_distance_ratio.value << "; volume_ratio: lbs "
            << with_lbs.volume_ratio.value.value_or(-1) << ", ccm "
            << with_ccm.volume_ratio.value.value_or(-1) << "\n";
  // Issue 4's acceptance test, on the default cylinder as the issue states it. When it
  // fails, look at the vertex of CCM's frame nearest the joint centre: so far it has been a
  // free (spline) vertex in the blend zone (at 120 degrees: ring 32, segment 10, inner side,
  // pulled 0.05 nearer the axis than LBS puts it).
  EXPECT_LT(*with_lbs.joint_min_distance_ratio.value, *with_ccm.joint_min_distance_ratio.value)
      << "CCM's elbow collapses further than LBS's";
}

}  // namespace
}  // namespace ccm::validators
