#include <gtest/gtest.h>

#include <ccm/kernel/cylinder_scene.hpp>
#include <ccm/kernel/lbs.hpp>
#include <cmath>

#include "rig_fixtures.hpp"

namespace ccm {
namespace {

double max_distance(std::span<const Vec3> a, std::span<const Vec3> b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

const Scene& small_cylinder() {
  static const Scene scene = make_cylinder_scene({.rings = 24, .segments = 16});
  return scene;
}

TEST(LinearBlendSkinning, ReproducesTheBindMeshInTheBindPose) {
  const Rig& rig = small_cylinder().rig;
  const LinearBlendSkinning lbs(rig);
  std::vector<Vec3> out(rig.bind_mesh.vertex_count());
  lbs.deform(Pose::identity(rig.skeleton.bone_count()), out);
  EXPECT_LT(max_distance(out, rig.bind_mesh.positions), 1e-12);
}

TEST(LinearBlendSkinning, RigidRootMotionMovesTheMeshRigidly) {
  const Rig& rig = small_cylinder().rig;
  const LinearBlendSkinning lbs(rig);
  Pose pose = Pose::identity(rig.skeleton.bone_count());
  const Affine motion =
      Eigen::Translation3d(0.3, -1.0, 2.0) * Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized());
  pose.local[0] = motion;
  std::vector<Vec3> out(rig.bind_mesh.vertex_count());
  lbs.deform(pose, out);
  std::vector<Vec3> expected;
  for (const Vec3& p : rig.bind_mesh.positions) expected.push_back(motion * p);
  EXPECT_LT(max_distance(out, expected), 1e-12);
}

TEST(LinearBlendSkinning, SingleWeightVertexFollowsItsBone) {
  const Scene& scene = small_cylinder();
  const Rig& rig = scene.rig;
  const LinearBlendSkinning lbs(rig);
  const Pose& pose = scene.animations[0].frames.back().pose;
  const auto s = rig.skeleton.skinning_matrices(pose);
  std::vector<Vec3> out(rig.bind_mesh.vertex_count());
  lbs.deform(pose, out);
  int checked = 0;
  for (std::size_t v = 0; v < out.size(); ++v) {
    const auto inf = rig.weights.of(v);
    if (inf.size() != 1) continue;
    const Vec3 expected =
        s[inf[0].bone].leftCols<3>() * rig.bind_mesh.positions[v] + s[inf[0].bone].col(3);
    EXPECT_LT((out[v] - expected).norm(), 1e-12) << "vertex " << v;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(LinearBlendSkinning, TwistCollapsesTheJointRingToCosHalfAngle) {
  const double r = 0.5;
  const Rig rig = testing::joint_ring_rig(1.0, r);
  const LinearBlendSkinning lbs(rig);
  for (const double deg : {30.0, 90.0, 150.0, 180.0}) {
    const double theta = deg * M_PI / 180.0;
    Pose pose = Pose::identity(2);
    pose.local[1] = Affine(Eigen::AngleAxisd(theta, Vec3::UnitX()));
    std::vector<Vec3> out(3);
    lbs.deform(pose, out);
    for (const Vec3& p : out)
      EXPECT_NEAR(std::hypot(p.y(), p.z()), r * std::abs(std::cos(theta / 2)), 1e-6) << deg;
  }
}

TEST(LinearBlendSkinning, RejectsOutputOfWrongSize) {
  const Rig& rig = small_cylinder().rig;
  const LinearBlendSkinning lbs(rig);
  std::vector<Vec3> out(3);
  EXPECT_ANY_THROW(lbs.deform(Pose::identity(2), out));
}

}  // namespace
}  // namespace ccm
