#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/core/skeleton.hpp>
#include <cmath>
#include <limits>
#include <string>

namespace ccm {
namespace {

Skeleton two_bones() {
  return Skeleton({Bone{"root", -1, Affine(Eigen::Translation3d(1, 2, 3))},
                   Bone{"child", 0, Affine(Eigen::Translation3d(2, 0, 0))}});
}

TEST(Skeleton, SkinningMatricesAreIdentityInBindPose) {
  const Skeleton sk = two_bones();
  for (const Mat34& s : sk.skinning_matrices(Pose::identity(2)))
    EXPECT_TRUE(s.isApprox(Mat34(Eigen::Matrix4d::Identity().topRows<3>()), 1e-15));
}

TEST(Skeleton, WorldBindComposesParentThenLocal) {
  const Skeleton sk = two_bones();
  EXPECT_TRUE(sk.world_bind()[1].translation().isApprox(Vec3(3, 2, 3)));
}

TEST(Skeleton, ForwardKinematicsMatchesHandComputedTwoBoneCase) {
  // Root rotated 90 degrees about z, child rotated 90 degrees about z: a point at the child's
  // bind origin plus one unit along x ends where hand-composition puts it.
  const Skeleton sk = two_bones();
  Pose pose = Pose::identity(2);
  const Affine rz(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  pose.local[0] = rz;
  pose.local[1] = rz;
  const auto s = sk.skinning_matrices(pose);
  // Bind world position of the probe: (4, 2, 3) (child origin (3,2,3) + x).
  const Vec3 probe(4, 2, 3);
  // By hand: W1 = T(1,2,3) Rz T(2,0,0) Rz; B1^-1 probe = (1, 0, 0).
  // Rz (1,0,0) = (0,1,0); + (2,0,0) = (2,1,0); Rz -> (-1,2,0); + (1,2,3) = (0,4,3).
  const Vec3 moved = s[1].leftCols<3>() * probe + s[1].col(3);
  EXPECT_NEAR((moved - Vec3(0, 4, 3)).norm(), 0.0, 1e-12);
  // The root's matrix rotates about the root's origin (1,2,3).
  const Vec3 root_probe(2, 2, 3);
  const Vec3 root_moved = s[0].leftCols<3>() * root_probe + s[0].col(3);
  EXPECT_NEAR((root_moved - Vec3(1, 3, 3)).norm(), 0.0, 1e-12);
}

TEST(Skeleton, RejectsParentAfterChild) {
  EXPECT_THROW(Skeleton({Bone{"a", 1, Affine::Identity()}, Bone{"b", -1, Affine::Identity()}}),
               SkeletonError);
}

TEST(Skeleton, RejectsPoseOfWrongSize) {
  EXPECT_THROW(two_bones().skinning_matrices(Pose::identity(3)), SkeletonError);
}

TEST(Skeleton, RejectsNonFinitePoseNamingTheBone) {
  // A NaN key in an imported clip must be an error naming the bone, not a mesh of NaNs.
  Pose pose = Pose::identity(2);
  pose.local[1].matrix()(0, 3) = std::numeric_limits<double>::quiet_NaN();
  try {
    two_bones().skinning_matrices(pose);
    FAIL() << "expected SkeletonError";
  } catch (const SkeletonError& e) {
    EXPECT_NE(std::string(e.what()).find("bone 1 ('child')"), std::string::npos) << e.what();
  }
  pose = Pose::identity(2);
  pose.local[0].linear()(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(two_bones().world_pose(pose), SkeletonError);
}

}  // namespace
}  // namespace ccm
