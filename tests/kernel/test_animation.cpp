#include <gtest/gtest.h>

#include <ccm/core/animation.hpp>
#include <ccm/core/errors.hpp>
#include <cmath>

namespace ccm {
namespace {

TEST(AngleSweep, IncludesBothEndsInExactSteps) {
  const auto a = angle_sweep(0, 150, 10);
  ASSERT_EQ(a.size(), 16u);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], 10.0 * k);
}

TEST(AngleSweep, KeepsTheLastAngleWhenTheStepDoesNotDivide) {
  const auto a = angle_sweep(0, 100, 30);
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a.back(), 100.0);
}

TEST(AngleSweep, RejectsNonPositiveStep) {
  EXPECT_THROW(angle_sweep(0, 10, 0), ccm::InputError);
}

TEST(RotationSweep, RotatesOnlyTheChosenBone) {
  const Skeleton sk({Bone{"a", -1, Affine::Identity()}, Bone{"b", 0, Affine::Identity()}});
  const auto anim = rotation_sweep("bend", sk, 1, Vec3::UnitZ(), {0, 90});
  ASSERT_EQ(anim.frames.size(), 2u);
  EXPECT_TRUE(anim.frames[1].pose.local[0].matrix().isIdentity());
  EXPECT_TRUE((anim.frames[1].pose.local[1] * Vec3::UnitX()).isApprox(Vec3::UnitY()));
}

TEST(RotationSweep, RejectsAMissingBoneAndAZeroAxis) {
  // A bone index past the skeleton wrote out of bounds; a zero axis gave NaN poses.
  const Skeleton sk({Bone{"a", -1, Affine::Identity()}, Bone{"b", 0, Affine::Identity()}});
  EXPECT_THROW(rotation_sweep("bend", sk, 2, Vec3::UnitZ(), {0, 90}), ccm::InputError);
  EXPECT_THROW(rotation_sweep("bend", sk, -1, Vec3::UnitZ(), {0, 90}), ccm::InputError);
  EXPECT_THROW(rotation_sweep("bend", sk, 1, Vec3::Zero(), {0, 90}), ccm::InputError);
}

TEST(RotationSweep, RejectsANanAngleNamingTheFrame) {
  // A NaN angle made a NaN pose that only the first deformer to meet it would notice.
  const Skeleton sk({Bone{"a", -1, Affine::Identity()}, Bone{"b", 0, Affine::Identity()}});
  try {
    rotation_sweep("bend", sk, 1, Vec3::UnitZ(), {0, std::nan(""), 90});
    FAIL() << "no error for a NaN angle";
  } catch (const ccm::InputError& e) {
    EXPECT_STREQ(e.what(), "rotation sweep 'bend': frame 1: angle nan is not finite");
  }
  EXPECT_THROW(rotation_sweep("bend", sk, 1, Vec3::UnitZ(), {HUGE_VAL}), ccm::InputError);
  EXPECT_THROW(angle_sweep(0, std::nan(""), 10), ccm::InputError);
}

}  // namespace
}  // namespace ccm
