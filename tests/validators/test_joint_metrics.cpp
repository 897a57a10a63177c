#include <gtest/gtest.h>

#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <cmath>
#include <thread>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

using ccm::testing::small_cylinder;

TEST(FrameValidatorJoints, BindPoseIsTheUnitOfTheRatiosAndHasNoStrain) {
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  const FrameMetrics m = validator.measure(Pose::identity(2), rig.bind_mesh.positions);
  ASSERT_EQ(m.joints.size(), 1u);
  EXPECT_EQ(m.joints[0].name, "elbow");
  ASSERT_TRUE(m.joint_min_distance_ratio.defined()) << m.joint_min_distance_ratio.reason;
  EXPECT_DOUBLE_EQ(*m.joint_min_distance_ratio.value, 1.0);
  EXPECT_EQ(*m.edge_strain_max.value, 0.0);
  EXPECT_EQ(*m.edge_strain_rms.value, 0.0);
  // A 24-gon tube: adjacent faces across a longitudinal edge fold by 360 / 24 degrees.
  ASSERT_TRUE(m.max_dihedral_deg.defined()) << m.max_dihedral_deg.reason;
  EXPECT_NEAR(*m.max_dihedral_deg.value, 360.0 / 24.0, 1e-9);
}

TEST(FrameValidatorJoints, RigidMotionChangesNoJointMetric) {
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  Pose pose = Pose::identity(2);
  const Affine motion =
      Eigen::Translation3d(0.5, -2.0, 1.0) * Eigen::AngleAxisd(1.1, Vec3(1, 2, 3).normalized());
  pose.local[0] = motion;
  std::vector<Vec3> frame;
  for (const Vec3& p : rig.bind_mesh.positions) frame.push_back(motion * p);
  const FrameMetrics m = validator.measure(pose, frame);
  EXPECT_NEAR(*m.joint_min_distance_ratio.value, 1.0, 1e-9);
  EXPECT_NEAR(*m.edge_strain_max.value, 0.0, 1e-9);
  EXPECT_NEAR(*m.max_dihedral_deg.value, 15.0, 1e-6);
  EXPECT_NEAR(*m.volume_ratio.value, 1.0, 1e-9);
}

TEST(FrameValidatorJoints, LbsElbowCollapsesAndFoldsAsItBends) {
  const Rig& rig = ccm::testing::wide_elbow_cylinder().rig;
  const FrameValidator validator(rig);
  const LinearBlendSkinning lbs(rig);
  const Pose p60 = ccm::testing::bend_pose(rig, 60.0);
  const Pose p120 = ccm::testing::bend_pose(rig, 120.0);
  const FrameMetrics m60 = validator.measure(p60, ccm::testing::deformed(lbs, rig, p60));
  const FrameMetrics m120 = validator.measure(p120, ccm::testing::deformed(lbs, rig, p120));
  EXPECT_LT(*m60.joint_min_distance_ratio.value, 1.0);
  EXPECT_LT(*m120.joint_min_distance_ratio.value, *m60.joint_min_distance_ratio.value);
  EXPECT_GT(*m120.max_dihedral_deg.value, *m60.max_dihedral_deg.value);
  EXPECT_GT(*m120.edge_strain_max.value, *m60.edge_strain_max.value);
  EXPECT_GT(*m60.edge_strain_rms.value, 0.0);
}

TEST(FrameValidatorJoints, NonFiniteFrameGivesNullsNotACrash) {
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  std::vector<Vec3> frame = rig.bind_mesh.positions;
  frame[7] = Vec3(std::nan(""), 0.0, 0.0);
  const FrameMetrics m = validator.measure(Pose::identity(2), frame, rig.bind_mesh.positions);
  EXPECT_FALSE(m.volume.defined());
  EXPECT_FALSE(m.self_intersections.defined());
  EXPECT_FALSE(m.joint_min_distance_ratio.defined());
  EXPECT_FALSE(m.edge_strain_max.defined());
  EXPECT_FALSE(m.rms_to_reference.defined());
  EXPECT_NE(m.volume.reason.find("vertex 7"), std::string::npos) << m.volume.reason;
  EXPECT_EQ(m.warnings.count("non_finite_positions"), 1u);
}

TEST(FrameValidatorJoints, NonManifoldMeshGivesNullSurfaceMetricsWithAReason) {
  // Three triangles on one edge: non-manifold.
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const Rig rig = ccm::testing::single_bone_rig(mesh, "fin");
  const FrameValidator validator(rig);
  EXPECT_GE(validator.bind_warnings().count("mesh_non_manifold"), 1u);
  const FrameMetrics m = validator.measure(Pose::identity(1), mesh.positions);
  EXPECT_FALSE(m.volume.defined());
  EXPECT_FALSE(m.self_intersections.defined());
  EXPECT_NE(m.self_intersections.reason.find("non-manifold"), std::string::npos);
  EXPECT_GE(m.warnings.count("metric_undefined"), 2u);
  // Edge strain needs no surface and stays defined.
  ASSERT_TRUE(m.edge_strain_max.defined());
  EXPECT_EQ(*m.edge_strain_max.value, 0.0);
}

TEST(FrameValidatorJoints, MeasuringIsDeterministicAcrossCallsAndThreads) {
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  const LinearBlendSkinning lbs(rig);
  const DualQuaternionSkinning dqs(rig);
  const Pose pose = ccm::testing::bend_pose(rig, 150.0);
  const std::vector<Vec3> frame = ccm::testing::deformed(lbs, rig, pose);
  const std::vector<Vec3> other = ccm::testing::deformed(dqs, rig, pose);
  const FrameMetrics a = validator.measure(pose, frame, other);
  FrameMetrics b;
  std::thread worker([&] { b = validator.measure(pose, frame, other); });
  worker.join();
  EXPECT_EQ(*a.volume.value, *b.volume.value);
  EXPECT_EQ(*a.self_intersections.value, *b.self_intersections.value);
  EXPECT_EQ(a.self_intersecting_faces, b.self_intersecting_faces);
  EXPECT_EQ(*a.hausdorff_to_reference.value, *b.hausdorff_to_reference.value);
  EXPECT_EQ(*a.joint_min_distance_ratio.value, *b.joint_min_distance_ratio.value);
  EXPECT_EQ(*a.max_dihedral_deg.value, *b.max_dihedral_deg.value);
}

}  // namespace
}  // namespace ccm::validators
