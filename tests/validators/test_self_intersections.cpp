#include <gtest/gtest.h>

#include <algorithm>
#include <ccm/deform/lbs.hpp>
#include <ccm/validators/frame_validator.hpp>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

using ccm::testing::small_cylinder;

TEST(FrameValidatorSelfIntersections, BindCylinderHasNone) {
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  const FrameMetrics m = validator.measure(Pose::identity(2), rig.bind_mesh.positions);
  ASSERT_TRUE(m.self_intersections.defined()) << m.self_intersections.reason;
  EXPECT_EQ(*m.self_intersections.value, 0.0);
  EXPECT_TRUE(m.self_intersecting_faces.empty());
}

TEST(FrameValidatorSelfIntersections, TwoCrossingTubesIntersect) {
  // The small cylinder plus a copy turned 90 degrees about z through the tube's middle: the
  // two tubes pierce each other's walls.
  const Mesh& tube = small_cylinder().rig.bind_mesh;
  const Mesh crossing = ccm::testing::crossing_tubes(tube);
  const Rig rig = ccm::testing::single_bone_rig(crossing, "crossing-tubes");
  const FrameValidator validator(rig);
  const FrameMetrics m = validator.measure(Pose::identity(1), rig.bind_mesh.positions);
  ASSERT_TRUE(m.self_intersections.defined()) << m.self_intersections.reason;
  EXPECT_GT(*m.self_intersections.value, 0.0);
  // Faces from both tubes are listed, each once, ascending.
  ASSERT_FALSE(m.self_intersecting_faces.empty());
  EXPECT_TRUE(std::is_sorted(m.self_intersecting_faces.begin(), m.self_intersecting_faces.end()));
  EXPECT_TRUE(
      std::adjacent_find(m.self_intersecting_faces.begin(), m.self_intersecting_faces.end()) ==
      m.self_intersecting_faces.end());
  EXPECT_LT(m.self_intersecting_faces.front(), tube.triangle_count());
  EXPECT_GE(m.self_intersecting_faces.back(), tube.triangle_count());
  // Every pair contributes two faces at most: the face list cannot outgrow twice the count.
  EXPECT_LE(m.self_intersecting_faces.size(),
            2 * static_cast<std::size_t>(*m.self_intersections.value));
  EXPECT_EQ(validator.bind_warnings().count("bind_self_intersections"), 1u);
}

TEST(FrameValidatorSelfIntersections, LbsInnerElbowInterpenetratesAt150Degrees) {
  // LBS's inner elbow folds into itself at large bends (the paper's motivating artefact).
  // The twist alone is not used: on this tube LBS's candy wrapper only crosses itself in the
  // last degree before 180, too close to the collapse to make a robust test.
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  const LinearBlendSkinning lbs(rig);
  const Pose pose = ccm::testing::bend_pose(rig, 150.0);
  const FrameMetrics m = validator.measure(pose, ccm::testing::deformed(lbs, rig, pose));
  ASSERT_TRUE(m.self_intersections.defined()) << m.self_intersections.reason;
  EXPECT_GT(*m.self_intersections.value, 0.0);
  EXPECT_FALSE(m.self_intersecting_faces.empty());
  // The volume is still reported, with the caveat that it is a winding-number volume.
  ASSERT_TRUE(m.volume.defined());
  EXPECT_NE(m.volume.reason.find("self-intersecting"), std::string::npos);
  // A small twist is clean: the count is not an artefact of deforming as such.
  const Pose mild = ccm::testing::rotation_pose(rig, 1, Vec3::UnitX(), 30.0);
  const FrameMetrics clean = validator.measure(mild, ccm::testing::deformed(lbs, rig, mild));
  ASSERT_TRUE(clean.self_intersections.defined());
  EXPECT_EQ(*clean.self_intersections.value, 0.0);
  EXPECT_TRUE(clean.volume.reason.empty()) << clean.volume.reason;
}

TEST(FrameValidatorSelfIntersections, DegenerateFacesMakeTheCountNullWithAReason) {
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  // Move vertex 1 onto vertex 0: the faces sharing that edge become segments.
  std::vector<Vec3> frame = rig.bind_mesh.positions;
  frame[1] = frame[0];
  const FrameMetrics m = validator.measure(Pose::identity(2), frame);
  EXPECT_FALSE(m.self_intersections.defined());
  EXPECT_NE(m.self_intersections.reason.find("degenerate"), std::string::npos);
  EXPECT_GE(m.warnings.count("degenerate_faces"), 1u);
  // The volume is still defined: a zero-area face adds nothing to it.
  EXPECT_TRUE(m.volume.defined()) << m.volume.reason;
}

}  // namespace
}  // namespace ccm::validators
