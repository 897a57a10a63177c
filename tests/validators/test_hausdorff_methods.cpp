// The shared-faces Hausdorff distance (validators/src/same_faces_hausdorff.cpp) against
// CGAL's bounded_error_symmetric_Hausdorff_distance, which knows nothing of the shared faces.
// Both promise a distance some point attains, at most the error bound below the true one, so
// on any pair of shapes they must agree to within that bound. The shapes are the frames the
// suite measures (LBS against DQS and CCM at small and large bends, on the cylinder and the
// arm) and a tube slid along its own axis, where every vertex's counterpart is far from the
// nearest point of the other surface. A wrong triangle bound (too small) or lower bound
// (not attained) shows as a disagreement larger than the error bound here.
#include <gtest/gtest.h>

#include <ccm/deform/ccm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <string>
#include <vector>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

double hausdorff(const Rig& rig, HausdorffMethod method, double error_bound,
                 const std::vector<Vec3>& frame, const std::vector<Vec3>& reference) {
  ValidatorOptions options;
  options.hausdorff_method = method;
  options.hausdorff_error_bound = error_bound;
  const FrameValidator validator(rig, options);
  const FrameMetrics m =
      validator.measure(Pose::identity(rig.skeleton.bone_count()), frame, reference);
  EXPECT_TRUE(m.hausdorff_to_reference.defined()) << m.hausdorff_to_reference.reason;
  return m.hausdorff_to_reference.value.value_or(-1.0);
}

// Returns the shared-faces distance after checking it against CGAL's.
double expect_agreement(const Rig& rig, const std::vector<Vec3>& frame,
                        const std::vector<Vec3>& reference, const std::string& what) {
  constexpr double kBound = 1e-3;  // the default, in limb radii
  const double shared = hausdorff(rig, HausdorffMethod::kSharedFaces, kBound, frame, reference);
  const double cgal = hausdorff(rig, HausdorffMethod::kCgal, kBound, frame, reference);
  EXPECT_NEAR(shared, cgal, kBound) << what;
  // Symmetric: the distance does not depend on which shape is the reference.
  const double swapped = hausdorff(rig, HausdorffMethod::kSharedFaces, kBound, reference, frame);
  EXPECT_NEAR(shared, swapped, kBound) << what << " (swapped)";
  return shared;
}

TEST(HausdorffMethods, SharedFacesAgreesWithCgalOnTheCylinderBend) {
  const Rig& rig = ccm::testing::default_cylinder().rig;
  const LinearBlendSkinning lbs(rig);
  const DualQuaternionSkinning dqs(rig);
  ShapeSample elbow;  // the reports' default sample: the DQS pose at 90 degrees
  elbow.pose = ccm::testing::bend_pose(rig, 90.0);
  elbow.positions = ccm::testing::deformed(dqs, rig, elbow.pose);
  const ControlClusterMethod ccm(rig, CcmParams{}, {elbow});
  for (const double deg : {20.0, 90.0, 150.0}) {
    const Pose pose = ccm::testing::bend_pose(rig, deg);
    const auto with_lbs = ccm::testing::deformed(lbs, rig, pose);
    const double d = expect_agreement(rig, with_lbs, ccm::testing::deformed(dqs, rig, pose),
                                      "lbs vs dqs at " + std::to_string(deg));
    EXPECT_GT(d, 0.0);  // the shapes differ: the test is not comparing zeros
    expect_agreement(rig, ccm::testing::deformed(ccm, rig, pose), with_lbs,
                     "ccm vs lbs at " + std::to_string(deg));
  }
}

TEST(HausdorffMethods, SharedFacesAgreesWithCgalOnTheArm) {
  const Scene scene = make_arm_scene();
  const Rig& rig = scene.rig;
  const LinearBlendSkinning lbs(rig);
  const DualQuaternionSkinning dqs(rig);
  for (const Animation& animation : scene.animations) {
    const Pose& pose = animation.frames.back().pose;
    expect_agreement(rig, ccm::testing::deformed(lbs, rig, pose),
                     ccm::testing::deformed(dqs, rig, pose), "arm " + animation.name);
  }
}

// The tube slid 0.3 along its axis: the walls coincide, so the distance is what the caps
// leave, 0.3 (each cap's points are 0.3 from the other cap's plane and from the wall's end),
// while every vertex is 0.3 from its counterpart and the wall's nearest faces are rings
// away. In limb radii: 0.3 / 0.5.
TEST(HausdorffMethods, ATubeSlidAlongItsAxisIsTheSlideApart) {
  const Rig& rig = ccm::testing::small_cylinder().rig;
  std::vector<Vec3> slid = rig.bind_mesh.positions;
  for (Vec3& p : slid) p.x() += 0.3;
  const double d = expect_agreement(rig, rig.bind_mesh.positions, slid, "slid tube");
  EXPECT_NEAR(d, 0.3 / rig.limb_radius, 1e-3);
}

// A coarse error bound may only lose accuracy downwards: each result is attained, so it is
// at most the true distance, and the fine one is within its bound of it.
TEST(HausdorffMethods, ACoarserErrorBoundOnlyLowersTheResultWithinItsBound) {
  const Rig& rig = ccm::testing::default_cylinder().rig;
  const LinearBlendSkinning lbs(rig);
  const DualQuaternionSkinning dqs(rig);
  const Pose pose = ccm::testing::bend_pose(rig, 120.0);
  const auto a = ccm::testing::deformed(lbs, rig, pose);
  const auto b = ccm::testing::deformed(dqs, rig, pose);
  const double fine = hausdorff(rig, HausdorffMethod::kSharedFaces, 1e-5, a, b);
  for (const double coarse_bound : {1e-3, 1e-2, 5e-2}) {
    const double coarse = hausdorff(rig, HausdorffMethod::kSharedFaces, coarse_bound, a, b);
    EXPECT_LE(coarse, fine + 1e-5) << coarse_bound;
    EXPECT_GE(coarse, fine - coarse_bound) << coarse_bound;
  }
}

}  // namespace
}  // namespace ccm::validators
