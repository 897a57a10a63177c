// The comparison on the cylinder bend: LBS's elbow collapses further than CCM's.
// CCM's elbow sample is the DQS pose at 90 degrees, as the reports build it by default.
#include <gtest/gtest.h>

#include <ccm/kernel/ccm.hpp>
#include <ccm/kernel/dqs.hpp>
#include <ccm/kernel/lbs.hpp>
#include <ccm/validators/arap_reference.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <cmath>
#include <iostream>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

ShapeSample elbow_sample(const Rig& rig, const std::vector<Vec3>& positions) {
  ShapeSample elbow;
  elbow.pose = ccm::testing::bend_pose(rig, 90.0);
  elbow.positions = positions;
  return elbow;
}

struct JointRatios {
  double lbs = 0.0, ccm = 0.0, lbs_volume = 0.0, ccm_volume = 0.0;
};

JointRatios at_120_degrees(const Rig& rig, const ShapeSample& elbow) {
  const ControlClusterMethod ccm(rig, CcmParams{}, {elbow});
  const LinearBlendSkinning lbs(rig);
  const FrameValidator validator(rig);
  const Pose pose = ccm::testing::bend_pose(rig, 120.0);
  const FrameMetrics with_lbs = validator.measure(pose, ccm::testing::deformed(lbs, rig, pose));
  const FrameMetrics with_ccm = validator.measure(pose, ccm::testing::deformed(ccm, rig, pose));
  EXPECT_TRUE(with_lbs.joint_min_distance_ratio.defined());
  EXPECT_TRUE(with_ccm.joint_min_distance_ratio.defined())
      << with_ccm.joint_min_distance_ratio.reason;
  return {with_lbs.joint_min_distance_ratio.value.value_or(0.0),
          with_ccm.joint_min_distance_ratio.value.value_or(0.0),
          with_lbs.volume_ratio.value.value_or(0.0), with_ccm.volume_ratio.value.value_or(0.0)};
}

// Issue 4's comparison with the reports' default elbow sample (the DQS pose at 90 degrees,
// `[samples] source = "dqs"`): LBS's elbow collapses further than CCM's at 120 degrees
// (measured: LBS 0.493, CCM 0.509), and CCM keeps more volume.
TEST(MethodComparison, LbsJointCollapsesFurtherThanCcmAt120DegreesOnTheDefaultCylinder) {
  const Rig& rig = ccm::testing::default_cylinder().rig;
  const DualQuaternionSkinning dqs(rig);
  const ShapeSample elbow =
      elbow_sample(rig, ccm::testing::deformed(dqs, rig, ccm::testing::bend_pose(rig, 90.0)));
  const JointRatios r = at_120_degrees(rig, elbow);
  std::cout << "[ METRICS  ] 120 deg joint_min_distance_ratio: lbs " << r.lbs << ", ccm " << r.ccm
            << "\n";
  EXPECT_LT(r.lbs, r.ccm);
  EXPECT_LT(std::abs(r.ccm_volume - 1.0), std::abs(r.lbs_volume - 1.0));
}

// Why the default sample is not the ARAP reference: ARAP with rigid limbs folds the inner
// elbow inwards (its own joint_min_distance_ratio at 120 degrees is ~0.04), and a sample cut
// from it puts CCM's inner-elbow knots where LBS puts them (measured 120 degrees: LBS 0.4925,
// CCM 0.4888). If the reference changes so that this stops holding, revisit the default.
TEST(MethodComparison, AnArapElbowSampleGivesCcmNoJointAdvantageOverLbs) {
  const Rig& rig = ccm::testing::default_cylinder().rig;
  const ArapReference arap(rig);
  const Pose pose90 = ccm::testing::bend_pose(rig, 90.0);
  const JointRatios r = at_120_degrees(rig, elbow_sample(rig, arap.solve(pose90).positions));
  const FrameValidator validator(rig);
  const Pose pose120 = ccm::testing::bend_pose(rig, 120.0);
  const FrameMetrics with_arap = validator.measure(pose120, arap.solve(pose120).positions);
  ASSERT_TRUE(with_arap.joint_min_distance_ratio.defined());
  EXPECT_LT(*with_arap.joint_min_distance_ratio.value, 0.5 * r.lbs) << "the reference folds";
  EXPECT_NEAR(r.ccm, r.lbs, 0.03);
}

}  // namespace
}  // namespace ccm::validators
