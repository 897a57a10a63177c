// Properties LBS, DQS and CoR share (issues 2, 28): the bind pose is reproduced, a rigid motion of
// the root moves the mesh rigidly, and a vertex with a single weight of 1 follows its bone.
#include <gtest/gtest.h>

#include <ccm/deform/cor.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/scenes/cylinder_scene.hpp>

namespace ccm {
namespace {

double max_distance(std::span<const Vec3> a, std::span<const Vec3> b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

template <class Method>
class RigidSkinning : public ::testing::Test {
 protected:
  const Scene scene = make_cylinder_scene({.rings = 24, .segments = 16});
  const Rig& rig = scene.rig;
  const Method method{rig};

  std::vector<Vec3> deform(const Pose& pose) const {
    std::vector<Vec3> out(rig.bind_mesh.vertex_count());
    method.deform(pose, out);
    return out;
  }
};

using Methods =
    ::testing::Types<LinearBlendSkinning, DualQuaternionSkinning, CenterOfRotationSkinning>;
TYPED_TEST_SUITE(RigidSkinning, Methods);

TYPED_TEST(RigidSkinning, ReproducesTheBindMeshInTheBindPose) {
  const auto out = this->deform(Pose::identity(this->rig.skeleton.bone_count()));
  EXPECT_LT(max_distance(out, this->rig.bind_mesh.positions), 1e-12);
}

TYPED_TEST(RigidSkinning, RigidRootMotionMovesTheMeshRigidly) {
  for (const Frame& frame :
       {this->scene.animations[0].frames.front(), this->scene.animations[0].frames.back()}) {
    Pose pose = frame.pose;
    const auto before = this->deform(pose);
    const Affine motion = Eigen::Translation3d(0.3, -1.0, 2.0) *
                          Eigen::AngleAxisd(2.5, Vec3(1, -1, 0.5).normalized());
    pose.local[0] = motion * pose.local[0];
    const auto after = this->deform(pose);
    std::vector<Vec3> expected;
    for (const Vec3& p : before) expected.push_back(motion * p);
    EXPECT_LT(max_distance(after, expected), 1e-9) << frame.angle_deg;
  }
}

TYPED_TEST(RigidSkinning, SingleWeightVertexFollowsItsBone) {
  const Pose& pose = this->scene.animations[0].frames.back().pose;
  const std::vector<Mat34> s = this->rig.skeleton.skinning_matrices(pose);
  const auto out = this->deform(pose);
  int checked = 0, moved = 0;
  for (std::size_t v = 0; v < out.size(); ++v) {
    const auto inf = this->rig.weights.of(v);
    if (inf.size() != 1) continue;
    const Vec3& p = this->rig.bind_mesh.positions[v];
    const Mat34& bone = s[inf[0].bone];
    const Vec3 expected = bone.leftCols<3>() * p + bone.col(3);
    ASSERT_LT((out[v] - expected).norm(), 1e-9) << "vertex " << v;
    ++checked;
    if ((out[v] - p).norm() > 1e-3) ++moved;
  }
  // Both bones, so that vertices of the moving bone are among them (not only the fixed one).
  EXPECT_GT(checked, 100);
  EXPECT_GT(moved, 50);
}

TYPED_TEST(RigidSkinning, RejectsOutputOfWrongSize) {
  std::vector<Vec3> out(3);
  EXPECT_ANY_THROW(this->method.deform(Pose::identity(2), out));
}

}  // namespace
}  // namespace ccm
