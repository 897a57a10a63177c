#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/validators/frame_validator.hpp>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

using ccm::testing::small_cylinder;

TEST(FrameValidatorReference, HausdorffOfAMeshToItselfIsZero) {
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  const LinearBlendSkinning lbs(rig);
  const Pose pose = ccm::testing::bend_pose(rig, 90.0);
  const std::vector<Vec3> frame = ccm::testing::deformed(lbs, rig, pose);
  const FrameMetrics m = validator.measure(pose, frame, frame);
  ASSERT_TRUE(m.hausdorff_to_reference.defined()) << m.hausdorff_to_reference.reason;
  EXPECT_EQ(*m.hausdorff_to_reference.value, 0.0);
  EXPECT_EQ(*m.rms_to_reference.value, 0.0);
  EXPECT_EQ(*m.max_to_reference.value, 0.0);
}

TEST(FrameValidatorReference, TranslatedCopyIsAtTheTranslationDistance) {
  const Rig& rig = small_cylinder().rig;
  ValidatorOptions options;
  const FrameValidator validator(rig, options);
  const double d = 0.1;  // in scene units; the limb radius is 0.5
  // Perpendicular to the tube, so the farthest points (the -y wall) are exactly d away.
  std::vector<Vec3> moved = rig.bind_mesh.positions;
  for (Vec3& v : moved) v += Vec3(0.0, d, 0.0);
  const FrameMetrics m = validator.measure(Pose::identity(2), rig.bind_mesh.positions, moved);
  const double expected = d / rig.limb_radius;
  ASSERT_TRUE(m.hausdorff_to_reference.defined()) << m.hausdorff_to_reference.reason;
  EXPECT_NEAR(*m.hausdorff_to_reference.value, expected, options.hausdorff_error_bound);
  EXPECT_NEAR(*m.rms_to_reference.value, expected, 1e-12);
  EXPECT_NEAR(*m.max_to_reference.value, expected, 1e-12);
}

// The surfaces share their faces, so the largest vertex distance bounds the Hausdorff
// distance; CGAL's bounded-error estimate alone came out at its error bound (1e-3 limb radii)
// for a reference 1e-14 away, larger than the per-vertex maximum beside it.
TEST(FrameValidatorReference, HausdorffNeverExceedsTheLargestVertexDistance) {
  const Rig& rig = small_cylinder().rig;
  ValidatorOptions options;
  const FrameValidator validator(rig, options);
  std::vector<Vec3> nudged = rig.bind_mesh.positions;
  nudged[7] += Vec3(0.0, 0.0, 1e-5 * rig.limb_radius);
  const FrameMetrics tiny = validator.measure(Pose::identity(2), rig.bind_mesh.positions, nudged);
  ASSERT_TRUE(tiny.hausdorff_to_reference.defined()) << tiny.hausdorff_to_reference.reason;
  EXPECT_NEAR(*tiny.max_to_reference.value, 1e-5, 1e-12);
  EXPECT_LE(*tiny.hausdorff_to_reference.value, *tiny.max_to_reference.value);
  EXPECT_GT(*tiny.hausdorff_to_reference.value, 0.0);

  const LinearBlendSkinning lbs(rig);
  const DualQuaternionSkinning dqs(rig);
  for (const double deg : {30.0, 90.0, 150.0}) {
    const Pose pose = ccm::testing::bend_pose(rig, deg);
    const FrameMetrics m = validator.measure(pose, ccm::testing::deformed(lbs, rig, pose),
                                             ccm::testing::deformed(dqs, rig, pose));
    ASSERT_TRUE(m.hausdorff_to_reference.defined()) << m.hausdorff_to_reference.reason;
    EXPECT_LE(*m.hausdorff_to_reference.value, *m.max_to_reference.value) << deg;
    EXPECT_GT(*m.hausdorff_to_reference.value, 0.0) << deg;
  }
}

TEST(FrameValidatorReference, NoReferenceGivesNullsWithAReasonAndNoWarning) {
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  const FrameMetrics m = validator.measure(Pose::identity(2), rig.bind_mesh.positions);
  EXPECT_FALSE(m.rms_to_reference.defined());
  EXPECT_FALSE(m.max_to_reference.defined());
  EXPECT_FALSE(m.hausdorff_to_reference.defined());
  EXPECT_NE(m.hausdorff_to_reference.reason.find("reference"), std::string::npos);
  EXPECT_EQ(m.warnings.total(), 0u);
}

TEST(FrameValidatorReference, WrongSizesAreRejectedByName) {
  const Rig& rig = small_cylinder().rig;
  const FrameValidator validator(rig);
  const std::vector<Vec3> short_frame(3, Vec3::Zero());
  EXPECT_THROW(validator.measure(Pose::identity(2), short_frame), ccm::LogicError);
  EXPECT_THROW(validator.measure(Pose::identity(2), rig.bind_mesh.positions, short_frame),
               ccm::LogicError);
}

}  // namespace
}  // namespace ccm::validators
