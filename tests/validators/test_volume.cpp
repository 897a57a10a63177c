#include <gtest/gtest.h>

#include <ccm/deform/lbs.hpp>
#include <ccm/validators/frame_validator.hpp>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

using ccm::testing::small_cylinder;
using ccm::testing::small_cylinder_params;

TEST(FrameValidatorVolume, ClosedCylinderMatchesTheAnalyticPrism) {
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  const FrameMetrics m =
      validator.measure(Pose::identity(rig.skeleton.bone_count()), rig.bind_mesh.positions);
  const double expected = ccm::testing::analytic_prism_volume(small_cylinder_params());
  ASSERT_TRUE(m.volume.defined()) << m.volume.reason;
  EXPECT_NEAR(*m.volume.value, expected, 1e-9 * expected);
  EXPECT_NEAR(*validator.bind_volume().value, expected, 1e-9 * expected);
  ASSERT_TRUE(m.volume_ratio.defined());
  EXPECT_NEAR(*m.volume_ratio.value, 1.0, 1e-12);
  EXPECT_FALSE(m.volume_capped);
  EXPECT_FALSE(m.inward_oriented);
  EXPECT_TRUE(m.volume.reason.empty()) << m.volume.reason;
}

TEST(FrameValidatorVolume, FlippedMeshIsReportedInwardWithPositiveVolumeAndRatio) {
  const Scene& scene = small_cylinder();
  Rig rig = scene.rig;
  for (Triangle& t : rig.bind_mesh.triangles) std::swap(t[1], t[2]);
  const FrameValidator validator(rig);
  EXPECT_EQ(validator.bind_warnings().count("mesh_inward_oriented"), 1u);
  const LinearBlendSkinning lbs(rig);
  const Pose pose = ccm::testing::bend_pose(rig, 60.0);
  const FrameMetrics flipped = validator.measure(pose, ccm::testing::deformed(lbs, rig, pose));
  // The same frame of the outward mesh, for comparison.
  const FrameValidator outward_validator(scene.rig);
  const FrameMetrics outward =
      outward_validator.measure(pose, ccm::testing::deformed(lbs, scene.rig, pose));
  EXPECT_TRUE(flipped.inward_oriented);
  ASSERT_TRUE(flipped.volume.defined()) << flipped.volume.reason;
  ASSERT_TRUE(flipped.volume_ratio.defined()) << flipped.volume_ratio.reason;
  EXPECT_GT(*flipped.volume.value, 0.0);
  EXPECT_GT(*flipped.volume_ratio.value, 0.0);
  EXPECT_NEAR(*flipped.volume.value, *outward.volume.value, 1e-12);
  EXPECT_NEAR(*flipped.volume_ratio.value, *outward.volume_ratio.value, 1e-12);
  EXPECT_LT(*outward.volume_ratio.value, 1.0);  // LBS loses volume at 60 degrees
}

TEST(FrameValidatorVolume, OpenMeshHasNullVolumeWithAReasonNotZero) {
  const Scene& scene = small_cylinder();
  const Rig rig = ccm::testing::single_bone_rig(
      ccm::testing::open_tube(scene.rig.bind_mesh, small_cylinder_params().segments), "open-tube");
  ValidatorOptions options;
  options.cap_open_meshes = false;
  const FrameValidator validator(rig, options);
  const FrameMetrics m = validator.measure(Pose::identity(1), rig.bind_mesh.positions);
  EXPECT_FALSE(m.volume.defined());
  EXPECT_FALSE(m.volume_ratio.defined());
  EXPECT_NE(m.volume.reason.find("open"), std::string::npos) << m.volume.reason;
  EXPECT_GE(m.warnings.count("metric_undefined"), 1u);
  EXPECT_EQ(validator.bind_warnings().count("mesh_open"), 1u);
  // The other surface metrics do not depend on a closed mesh.
  ASSERT_TRUE(m.self_intersections.defined()) << m.self_intersections.reason;
  EXPECT_EQ(*m.self_intersections.value, 0.0);
}

TEST(FrameValidatorVolume, CappedOpenMeshGivesTheCappedVolumeInEveryFrame) {
  const Scene& scene = small_cylinder();
  const CylinderParams p = small_cylinder_params();
  const Rig rig = ccm::testing::single_bone_rig(
      ccm::testing::open_tube(scene.rig.bind_mesh, p.segments), "open-tube");
  const FrameValidator validator(rig);
  // Two holes of `segments` vertices, each closed by segments - 2 triangles.
  EXPECT_EQ(validator.cap_triangles().size(), static_cast<std::size_t>(2 * (p.segments - 2)));
  const double expected = ccm::testing::analytic_prism_volume(p);
  const FrameMetrics bind = validator.measure(Pose::identity(1), rig.bind_mesh.positions);
  ASSERT_TRUE(bind.volume.defined()) << bind.volume.reason;
  EXPECT_TRUE(bind.volume_capped);
  EXPECT_NEAR(*bind.volume.value, expected, 1e-9 * expected);
  // The caps are reused (they move with their rim): scaling the frame by 2 scales by 8.
  std::vector<Vec3> scaled = rig.bind_mesh.positions;
  for (Vec3& v : scaled) v *= 2.0;
  const FrameMetrics big = validator.measure(Pose::identity(1), scaled);
  ASSERT_TRUE(big.volume_ratio.defined()) << big.volume_ratio.reason;
  EXPECT_NEAR(*big.volume_ratio.value, 8.0, 1e-9);
  EXPECT_TRUE(big.volume_capped);
}

TEST(FrameValidatorVolume, LbsVolumeRatioDecreasesMonotonicallyOverTheDefaultBendSweep) {
  const Scene& scene = ccm::testing::default_cylinder();
  const Rig& rig = scene.rig;
  const FrameValidator validator(rig);
  const LinearBlendSkinning lbs(rig);
  const Animation* bend = scene.find_animation("bend");
  ASSERT_NE(bend, nullptr);
  ASSERT_GE(bend->frames.size(), 10u);
  double previous = 0.0;
  for (std::size_t f = 0; f < bend->frames.size(); ++f) {
    const Frame& frame = bend->frames[f];
    const FrameMetrics m =
        validator.measure(frame.pose, ccm::testing::deformed(lbs, rig, frame.pose));
    ASSERT_TRUE(m.volume_ratio.defined()) << frame.angle_deg << ": " << m.volume_ratio.reason;
    if (f == 0) {
      EXPECT_NEAR(*m.volume_ratio.value, 1.0, 1e-12);
    } else {
      EXPECT_LT(*m.volume_ratio.value, previous) << "at " << frame.angle_deg << " degrees";
    }
    previous = *m.volume_ratio.value;
  }
}

}  // namespace
}  // namespace ccm::validators
