#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/deform/ccm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/deform/psd.hpp>
#include <ccm/io/mesh_topology.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cmath>
#include <cstring>

namespace ccm {
namespace {

void expect_closed_outward_manifold(const Mesh& mesh) {
  const TopologyReport topo = analyse_topology(mesh);
  EXPECT_TRUE(topo.manifold);
  EXPECT_TRUE(topo.closed);
  EXPECT_TRUE(topo.consistently_oriented);
  EXPECT_EQ(topo.components, 1u);
  EXPECT_GT(signed_volume(mesh), 0.0) << "outward orientation gives a positive volume";
}

TEST(CylinderScene, IsClosedManifoldAndOutwardOriented) {
  expect_closed_outward_manifold(make_cylinder_scene().rig.bind_mesh);
}

TEST(CylinderScene, HasTheRequestedVertexCountAndGroups) {
  const CylinderParams p{.rings = 40, .segments = 20};
  const Scene s = make_cylinder_scene(p);
  const Rig& rig = s.rig;
  EXPECT_EQ(rig.bind_mesh.vertex_count(), 40u * 20u + 2u);
  EXPECT_EQ(rig.bind_mesh.triangle_count(), 2u * 39u * 20u + 2u * 20u);
  EXPECT_EQ(rig.layout.count(ClusterKind::kSample), 4u);
  EXPECT_GT(rig.layout.count(ClusterKind::kProcedural), 0u);
  EXPECT_GT(rig.layout.count(ClusterKind::kLbs), 0u);
  EXPECT_GT(rig.layout.count(ClusterKind::kFree), 0u);
  // A chain per column, and one round each of the two sample rings.
  EXPECT_EQ(rig.layout.chains.size(), 20u + 2u);
  // The sample cluster sits at the inner elbow: +y side, next to the joint.
  for (std::size_t v = 0; v < rig.bind_mesh.vertex_count(); ++v) {
    if (rig.layout.kind[v] != ClusterKind::kSample) continue;
    const Vec3& p0 = rig.bind_mesh.positions[v];
    EXPECT_GT(p0.y(), 0.9 * p.radius);
    EXPECT_LT(std::abs(p0.x() - p.length / 2), 2.0 * p.length / (p.rings - 1));
  }
  // Biceps on the upper bone's flexion side only.
  for (std::size_t v = 0; v < rig.bind_mesh.vertex_count(); ++v) {
    if (rig.layout.kind[v] != ClusterKind::kProcedural) continue;
    EXPECT_GT(rig.bind_mesh.positions[v].y(), 0.0);
    EXPECT_EQ(rig.weights.dominant(v).bone, 0u);
  }
}

TEST(CylinderScene, VolumeApproachesTheCylinder) {
  // The polygonal prism with segments = 48 holds (48/2pi) sin(2pi/48) of the round volume.
  const CylinderParams p{};
  const double expected =
      0.5 * p.segments * std::sin(2 * M_PI / p.segments) * p.radius * p.radius * p.length;
  EXPECT_NEAR(signed_volume(make_cylinder_scene(p).rig.bind_mesh), expected, 1e-9 * expected);
}

TEST(CylinderScene, WeightsBlendSmoothlyAcrossTheJointOnly) {
  const CylinderParams p{};
  const Scene s = make_cylinder_scene(p);
  const Rig& rig = s.rig;
  const double joint = p.length / 2, half_width = p.blend_half_width;
  std::vector<std::pair<double, double>> child_weight;  // (x, weight of bone 1)
  std::size_t blended = 0;
  for (std::size_t v = 0; v < rig.bind_mesh.vertex_count(); ++v) {
    const double x = rig.bind_mesh.positions[v].x();
    const auto inf = rig.weights.of(v);
    // Outside the configured zone (not a looser bound): one bone, the one on that side.
    if (std::abs(x - joint) >= half_width) {
      ASSERT_EQ(inf.size(), 1u) << v;
      EXPECT_EQ(inf[0].bone, x < joint ? 0u : 1u) << v;
    } else if (inf.size() == 2) {
      ++blended;
    }
    double sum = 0, w1 = 0;
    for (const auto& i : inf) {
      sum += i.weight;
      if (i.bone == 1) w1 = i.weight;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    child_weight.emplace_back(x, w1);
  }
  EXPECT_GT(blended, 0u);
  // Smooth: the child's weight never falls along the limb, and is one half at the joint.
  std::sort(child_weight.begin(), child_weight.end());
  for (std::size_t k = 1; k < child_weight.size(); ++k)
    EXPECT_GE(child_weight[k].second, child_weight[k - 1].second - 1e-12) << child_weight[k].first;
  for (const auto& [x, w] : child_weight) {
    if (std::abs(x - joint) < 1e-9) {
      EXPECT_NEAR(w, 0.5, 1e-9);
    }
  }
}

TEST(CylinderScene, ScalesToAMillionVertices) {
  const Scene s = make_cylinder_scene({.rings = 1000, .segments = 1000});
  EXPECT_EQ(s.rig.bind_mesh.vertex_count(), 1'000'002u);
}

TEST(CylinderScene, RejectsImpossibleParameters) {
  EXPECT_THROW(make_cylinder_scene({.rings = 2}), ccm::InputError);
  EXPECT_THROW(make_cylinder_scene({.radius = -1.0}), ccm::InputError);
}

TEST(CylinderScene, BendAnimationSweepsZeroToOneFiftyByTen) {
  const Scene s = make_cylinder_scene();
  ASSERT_EQ(s.animations.size(), 1u);
  const Animation& bend = s.animations[0];
  ASSERT_EQ(bend.frames.size(), 16u);
  EXPECT_DOUBLE_EQ(bend.frames.back().angle_deg, 150.0);
}

TEST(ArmScene, IsClosedManifoldAndOutwardOriented) {
  const Scene s = make_arm_scene();
  expect_closed_outward_manifold(s.rig.bind_mesh);
  EXPECT_EQ(s.rig.skeleton.bone_count(), 3u);
  EXPECT_EQ(s.rig.joints.size(), 2u);
  EXPECT_EQ(s.rig.layout.count(ClusterKind::kSample), 4u);
  EXPECT_GT(s.rig.layout.count(ClusterKind::kProcedural), 0u);
  ASSERT_NE(s.find_animation("twist"), nullptr);
  EXPECT_EQ(s.find_animation("twist")->frames.size(), 13u);
  ASSERT_NE(s.find_animation("bend+twist"), nullptr);
}

TEST(ArmScene, CrossSectionsAreEllipticAndTapered) {
  const Scene s = make_arm_scene();
  double shoulder_y = 0, wrist_y = 0, wrist_z = 0;
  const ArmParams p{};
  for (const Vec3& q : s.rig.bind_mesh.positions) {
    if (q.x() < 1e-9) shoulder_y = std::max(shoulder_y, std::abs(q.y()));
    if (std::abs(q.x() - (p.upper_length + p.forearm_length)) < 0.04) {
      wrist_y = std::max(wrist_y, std::abs(q.y()));
      wrist_z = std::max(wrist_z, std::abs(q.z()));
    }
  }
  EXPECT_GT(shoulder_y, wrist_y);
  EXPECT_LT(wrist_z, wrist_y);
}

// Bit-identical output across runs and thread counts: every vertex is computed on its own.
std::vector<Vec3> deform_with_threads(const Deformer& d, const Rig& rig, const Pose& pose,
                                      int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  std::vector<Vec3> out(rig.bind_mesh.vertex_count());
  d.deform(pose, out);
  return out;
}

TEST(Determinism, ScenesAndDeformersAreBitIdenticalAcrossRunsAndThreads) {
  const Scene a = make_arm_scene({.rings = 48, .segments = 24});
  const Scene b = make_arm_scene({.rings = 48, .segments = 24});
  ASSERT_EQ(a.rig.bind_mesh.positions.size(), b.rig.bind_mesh.positions.size());
  EXPECT_EQ(std::memcmp(a.rig.bind_mesh.positions.data(), b.rig.bind_mesh.positions.data(),
                        a.rig.bind_mesh.positions.size() * sizeof(Vec3)),
            0);
  const Pose& pose = a.find_animation("bend+twist")->frames[7].pose;
  const LinearBlendSkinning lbs(a.rig);
  const DualQuaternionSkinning dqs(a.rig);
  // PSD and CCM too: a sample at 90 degrees of bend (its DQS shape stands in for a sculpt).
  const Animation* bend = a.find_animation("bend");
  ASSERT_NE(bend, nullptr);
  const Frame* at_90 = nullptr;
  for (const Frame& f : bend->frames)
    if (f.angle_deg == 90.0) at_90 = &f;
  ASSERT_NE(at_90, nullptr);
  std::vector<ShapeSample> samples{{at_90->pose, deform_with_threads(dqs, a.rig, at_90->pose, 1)}};
  const PoseSpaceDeformation psd(a.rig, samples);
  const ControlClusterMethod ccm(a.rig, {}, samples);
  ASSERT_GT(psd.sample_vertices(), 0u);
  ASSERT_GT(ccm.spline_vertices(), 0u);
  for (const Deformer* d :
       {static_cast<const Deformer*>(&lbs), static_cast<const Deformer*>(&dqs),
        static_cast<const Deformer*>(&psd), static_cast<const Deformer*>(&ccm)}) {
    const auto one = deform_with_threads(*d, a.rig, pose, 1);
    const auto two = deform_with_threads(*d, a.rig, pose, 2);
    const auto again = deform_with_threads(*d, a.rig, pose, 2);
    EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(Vec3)), 0) << d->name();
    EXPECT_EQ(std::memcmp(two.data(), again.data(), two.size() * sizeof(Vec3)), 0) << d->name();
  }
}

}  // namespace
}  // namespace ccm
