// The comparison on the cylinder bend: LBS's elbow collapses further than CCM's.
// CCM's elbow sample is the DQS pose at 90 degrees, as the reports build it by default.
#include <gtest/gtest.h>

#include <ccm/deform/ccm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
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

JointRatios at_120_degrees(const Rig& rig, const ShapeSample& elbow, const CcmParams& params = {}) {
  const ControlClusterMethod ccm(rig, params, {elbow});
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
// (measured: LBS 0.493, CCM 0.978 with the free joint and bone-frame chains of issue 15),
// and CCM keeps more volume.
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

// Why the default sample blend is the collapse blend: PSD's RBF gives a single 90-degree
// sample 0.36 of its correction at 30 degrees, where LBS has lost 0.12 of what it loses at 90,
// so the four sample vertices stand proud of their neighbours (measured on the default
// cylinder: max_dihedral_deg 85 at 30 degrees, 135 self-intersecting pairs at 60 against
// LBS's 66; with the collapse blend 33 and 72. With the free joint and bone-frame chains of
// issue 15: 55 and 112 against 13 and 56).
TEST(MethodComparison, TheCollapseBlendKeepsCcmsElbowSampleFlushAtSmallBends) {
  const Rig& rig = ccm::testing::default_cylinder().rig;
  const DualQuaternionSkinning dqs(rig);
  const ShapeSample elbow =
      elbow_sample(rig, ccm::testing::deformed(dqs, rig, ccm::testing::bend_pose(rig, 90.0)));
  CcmParams rbf;
  rbf.sample_blend = SampleBlend::kPoseSpaceRbf;
  const ControlClusterMethod with_collapse(rig, CcmParams{}, {elbow}), with_rbf(rig, rbf, {elbow});
  const LinearBlendSkinning lbs(rig);
  const FrameValidator validator(rig);
  const auto measure = [&](const Deformer& d, double deg) {
    const Pose pose = ccm::testing::bend_pose(rig, deg);
    return validator.measure(pose, ccm::testing::deformed(d, rig, pose));
  };
  const FrameMetrics collapse30 = measure(with_collapse, 30), rbf30 = measure(with_rbf, 30);
  ASSERT_TRUE(collapse30.max_dihedral_deg.defined() && rbf30.max_dihedral_deg.defined());
  std::cout << "[ METRICS  ] 30 deg max_dihedral_deg: collapse "
            << *collapse30.max_dihedral_deg.value << ", rbf " << *rbf30.max_dihedral_deg.value
            << "\n";
  EXPECT_LT(*collapse30.max_dihedral_deg.value, 0.5 * *rbf30.max_dihedral_deg.value);
  const FrameMetrics collapse60 = measure(with_collapse, 60), rbf60 = measure(with_rbf, 60),
                     lbs60 = measure(lbs, 60);
  const double c = *collapse60.self_intersections.value, r = *rbf60.self_intersections.value,
               l = *lbs60.self_intersections.value;
  std::cout << "[ METRICS  ] 60 deg self_intersections: collapse " << c << ", rbf " << r << ", lbs "
            << l << "\n";
  EXPECT_LT(c, r);
  EXPECT_LT(c, 1.2 * l);
}

// Why the default sample is not the ARAP reference: ARAP with rigid limbs folds the inner
// elbow inwards (its own joint_min_distance_ratio at 120 degrees is ~0.04). With the paper's
// world-space splines a sample cut from it puts CCM's inner-elbow knots where LBS puts them
// (measured 120 degrees: LBS 0.493, CCM 0.484); in the bones' frame (the default) it drags
// the inner elbow in from the DQS sample's 0.978 to 0.687. If the reference changes so that
// this stops holding, revisit the default.
TEST(MethodComparison, AnArapElbowSampleGivesCcmNoJointAdvantageOverLbs) {
  const Rig& rig = ccm::testing::default_cylinder().rig;
  const ArapReference arap(rig);
  const Pose pose90 = ccm::testing::bend_pose(rig, 90.0);
  const ShapeSample folded = elbow_sample(rig, arap.solve(pose90).positions);
  CcmParams world;
  world.spline_frame = SplineFrame::kWorld;
  const JointRatios r = at_120_degrees(rig, folded, world);
  const DualQuaternionSkinning dqs(rig);
  const JointRatios bone_folded = at_120_degrees(rig, folded),
                    bone_dqs = at_120_degrees(
                        rig, elbow_sample(rig, ccm::testing::deformed(dqs, rig, pose90)));
  EXPECT_LT(bone_folded.ccm, bone_dqs.ccm - 0.2) << "the folded sculpt is carried in";
  const FrameValidator validator(rig);
  const Pose pose120 = ccm::testing::bend_pose(rig, 120.0);
  const FrameMetrics with_arap = validator.measure(pose120, arap.solve(pose120).positions);
  ASSERT_TRUE(with_arap.joint_min_distance_ratio.defined());
  EXPECT_LT(*with_arap.joint_min_distance_ratio.value, 0.5 * r.lbs) << "the reference folds";
  EXPECT_NEAR(r.ccm, r.lbs, 0.03);
}

}  // namespace
}  // namespace ccm::validators
