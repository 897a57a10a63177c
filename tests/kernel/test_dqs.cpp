#include <gtest/gtest.h>

#include <bit>
#include <ccm/core/errors.hpp>
#include <ccm/deform/dqs.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "rig_fixtures.hpp"

namespace ccm {
namespace {

TEST(DualQuaternion, RoundTripsARigidTransform) {
  const Affine t =
      Eigen::Translation3d(1, -2, 0.5) * Eigen::AngleAxisd(1.1, Vec3(0, 1, 1).normalized());
  const Mat34 m = t.matrix().topRows<3>();
  const auto dq = DualQuaternion::from_rigid(m);
  EXPECT_TRUE(dq.to_matrix().isApprox(m, 1e-12));
  const Vec3 p(0.3, 0.4, -0.2);
  EXPECT_LT((dq.transform(p) - t * p).norm(), 1e-12);
}

TEST(DualQuaternion, ScaledMatrixGivesItsRotationNotADistortedOne) {
  // Imported clips may scale a bone. The quaternion of a scaled matrix (Eigen's trace
  // formula) is not its rotation's: 2 x Rz(90) came out as a rotation of about 106 degrees.
  const Eigen::AngleAxisd rotation(M_PI / 2, Vec3(0.3, -0.2, 1.0).normalized());
  const Vec3 translation(0.5, -1.0, 2.0);
  for (const Eigen::Vector3d& scale : {Eigen::Vector3d(2, 2, 2), Eigen::Vector3d(0.5, 0.5, 0.5),
                                       Eigen::Vector3d(1.0 + 1e-3, 1.0, 1.0 - 1e-3)}) {
    Mat34 m;
    m.leftCols<3>() = rotation.toRotationMatrix() * scale.asDiagonal();
    m.col(3) = translation;
    const auto dq = DualQuaternion::from_rigid(m);
    const Quat q(dq.real[0], dq.real[1], dq.real[2], dq.real[3]);
    EXPECT_LT(q.angularDistance(Quat(rotation)), 1e-9) << scale.transpose();
    EXPECT_LT((dq.transform(Vec3::Zero()) - translation).norm(), 1e-12) << scale.transpose();
  }
}

TEST(DualQuaternion, BlendRejectsMismatchedEmptyAndZeroWeights) {
  // Each read past a span or returned NaN from a zero norm.
  const std::vector<DualQuaternion> two(2);
  const std::vector<double> one_weight{1.0}, zero_weights{0.0, 0.0};
  EXPECT_THROW(blend_dual_quaternions(two, one_weight), LogicError);
  EXPECT_THROW(blend_dual_quaternions({}, {}), LogicError);
  EXPECT_THROW(blend_dual_quaternions(two, zero_weights), LogicError);
  const std::vector<double> halves{0.5, 0.5};
  EXPECT_TRUE(blend_dual_quaternions(two, halves)
                  .to_matrix()
                  .isApprox(Mat34(Eigen::Matrix4d::Identity().topRows<3>())));
}

TEST(DualQuaternionSkinning, TwistKeepsTheJointRingRadius) {
  const double r = 0.5;
  const Rig rig = testing::joint_ring_rig(1.0, r);
  const DualQuaternionSkinning dqs(rig);
  for (const double deg : {30.0, 90.0, 150.0, 179.0}) {
    Pose pose = Pose::identity(2);
    pose.local[1] = Affine(Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitX()));
    std::vector<Vec3> out(3);
    dqs.deform(pose, out);
    for (const Vec3& p : out) {
      EXPECT_NEAR(std::hypot(p.y(), p.z()), r, 1e-6) << deg;
      EXPECT_NEAR(p.x(), 1.0, 1e-6) << deg;
    }
  }
}

TEST(DualQuaternionSkinning, NegatingAnInputQuaternionGivesTheSameResult) {
  const Rig rig = testing::joint_ring_rig();
  Pose pose = Pose::identity(2);
  pose.local[1] = Affine(Eigen::AngleAxisd(2.0, Vec3(0.2, 1, 0.3).normalized()));
  auto bones = DualQuaternionSkinning::bone_dual_quaternions(rig.skeleton.skinning_matrices(pose));
  const auto a = DualQuaternionSkinning::blended(rig.weights.of(0), bones);
  for (auto& b : bones) {  // negate each bone in turn: q and -q are the same rigid motion
    b.real = -b.real;
    b.dual = -b.dual;
    const auto c = DualQuaternionSkinning::blended(rig.weights.of(0), bones);
    const Vec3 p = rig.bind_mesh.positions[0];
    EXPECT_LT((a.transform(p) - c.transform(p)).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace ccm

namespace ccm {
namespace {

// The hand-written hot loop against the Eigen expressions it replaces, to the bit: random
// bones (some quaternions flipped, so the hemisphere rule is exercised), one to four
// influences of random weight, random points.
TEST(DualQuaternionSkinning, SkinPointGivesTheBitsOfBlendedThenTransform) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<DualQuaternion> bones;
  for (int b = 0; b < 8; ++b) {
    const Quat q = Quat(Eigen::Vector4d(unit(rng), unit(rng), unit(rng), unit(rng))).normalized();
    Mat34 m;
    m.leftCols<3>() = q.toRotationMatrix();
    m.col(3) = Vec3(unit(rng), unit(rng), unit(rng)) * 3.0;
    bones.push_back(DualQuaternion::from_rigid(m));
    if (b % 3 == 1) {
      bones.back().real = -bones.back().real;
      bones.back().dual = -bones.back().dual;
    }
  }
  std::size_t differing = 0;
  for (int i = 0; i < 200000; ++i) {
    std::vector<Influence> influences(1 + rng() % 4);
    for (Influence& inf : influences)
      inf = {static_cast<std::uint32_t>(rng() % 8), 0.5 * (1.0 + unit(rng))};
    const Vec3 p(unit(rng), unit(rng), unit(rng));
    const Vec3 expected = DualQuaternionSkinning::blended(influences, bones).transform(p);
    const Vec3 fast = DualQuaternionSkinning::skin_point(influences, bones.data(), p);
    for (int k = 0; k < 3; ++k)
      if (std::bit_cast<std::uint64_t>(fast[k]) != std::bit_cast<std::uint64_t>(expected[k]))
        ++differing;
  }
  EXPECT_EQ(differing, 0u);
}

// blend_dual_quaternions is the same blend as DQS's, to the bit.
TEST(DualQuaternionSkinning, BlendDualQuaternionsIsTheDqsBlend) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<DualQuaternion> bones;
  for (int b = 0; b < 6; ++b) {
    const Quat q = Quat(Eigen::Vector4d(unit(rng), unit(rng), unit(rng), unit(rng))).normalized();
    Mat34 m;
    m.leftCols<3>() = q.toRotationMatrix();
    m.col(3) = Vec3(unit(rng), unit(rng), unit(rng));
    bones.push_back(DualQuaternion::from_rigid(m));
    if (b % 2 == 1) bones.back().real = -bones.back().real, bones.back().dual = -bones.back().dual;
  }
  for (int i = 0; i < 2000; ++i) {
    std::vector<Influence> influences(1 + rng() % 4);
    std::vector<DualQuaternion> dqs;
    std::vector<double> weights;
    for (Influence& inf : influences) {
      inf = {static_cast<std::uint32_t>(rng() % 6), 0.5 * (1.0 + unit(rng))};
      dqs.push_back(bones[inf.bone]);
      weights.push_back(inf.weight);
    }
    const DualQuaternion a = DualQuaternionSkinning::blended(influences, bones);
    const DualQuaternion b = blend_dual_quaternions(dqs, weights);
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.real[k]), std::bit_cast<std::uint64_t>(b.real[k]));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.dual[k]), std::bit_cast<std::uint64_t>(b.dual[k]));
    }
  }
}

}  // namespace
}  // namespace ccm
