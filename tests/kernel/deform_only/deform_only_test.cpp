// Linked with ccm_deform alone (tests/CMakeLists.txt): a program that only deforms builds
// without the IO layer's Assimp, OpenMesh and JSON. Two bones along x, a triangle strip
// between them; LBS and DQS must reproduce the bind pose and move a rigid vertex rigidly.
#include <gtest/gtest.h>

#include <ccm/core/rig.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <cmath>

namespace ccm {
namespace {

Rig two_bone_strip() {
  Rig rig;
  rig.name = "strip";
  for (int i = 0; i <= 4; ++i) {
    rig.bind_mesh.positions.push_back(Vec3(i * 0.5, 0.0, 0.0));
    rig.bind_mesh.positions.push_back(Vec3(i * 0.5, 1.0, 0.0));
  }
  for (std::uint32_t i = 0; i < 4; ++i) {
    rig.bind_mesh.triangles.push_back({2 * i, 2 * i + 2, 2 * i + 1});
    rig.bind_mesh.triangles.push_back({2 * i + 1, 2 * i + 2, 2 * i + 3});
  }
  Bone root{"upper", -1, Affine::Identity()};
  Bone child{"lower", 0, Affine(Eigen::Translation3d(1.0, 0.0, 0.0))};
  rig.skeleton = Skeleton({root, child});
  std::vector<std::vector<Influence>> influences;
  for (std::size_t v = 0; v < rig.bind_mesh.vertex_count(); ++v) {
    const double x = rig.bind_mesh.positions[v].x();
    if (x < 0.75)
      influences.push_back({{0, 1.0}});
    else if (x > 1.25)
      influences.push_back({{1, 1.0}});
    else
      influences.push_back({{0, 0.5}, {1, 0.5}});
  }
  rig.weights = SkinWeights::from_lists(influences, 2, WeightPolicy::kStrict, "strip");
  rig.layout.kind.assign(rig.bind_mesh.vertex_count(), ClusterKind::kLbs);
  rig.layout.procedural_weight.assign(rig.bind_mesh.vertex_count(), 0.0);
  return rig;
}

TEST(DeformOnly, LbsAndDqsReproduceTheBindPoseAndMoveTheTipRigidly) {
  const Rig rig = two_bone_strip();
  const LinearBlendSkinning lbs(rig);
  const DualQuaternionSkinning dqs(rig);
  const std::size_t n = rig.bind_mesh.vertex_count();
  for (const Deformer* d :
       {static_cast<const Deformer*>(&lbs), static_cast<const Deformer*>(&dqs)}) {
    std::vector<Vec3> out(n);
    d->deform(Pose::identity(2), out);
    for (std::size_t v = 0; v < n; ++v)
      EXPECT_LT((out[v] - rig.bind_mesh.positions[v]).norm(), 1e-12);
    // The child turned 90 degrees about z at its joint (x = 1): the tip (2, 0) goes to (1, 1).
    Pose bent = Pose::identity(2);
    bent.local[1] = Affine(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
    d->deform(bent, out);
    EXPECT_LT((out[8] - Vec3(1.0, 1.0, 0.0)).norm(), 1e-12) << d->name();
    EXPECT_LT((out[0] - rig.bind_mesh.positions[0]).norm(), 1e-12) << d->name();
  }
}

}  // namespace
}  // namespace ccm
