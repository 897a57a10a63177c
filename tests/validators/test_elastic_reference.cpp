#include <gtest/gtest.h>

#include <ccm/kernel/dqs.hpp>
#include <ccm/kernel/skin_weights.hpp>
#include <ccm/validators/elastic_reference.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <chrono>
#include <cstdlib>
#include <iostream>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

// 24 x 16: small enough that a 0-120 degree sweep is a fraction of a second.
const Scene& tiny_cylinder() {
  static const Scene scene = [] {
    CylinderParams p;
    p.rings = 24;
    p.segments = 16;
    return make_cylinder_scene(p);
  }();
  return scene;
}

const ElasticReference& tiny_reference() {
  static const ElasticReference reference(tiny_cylinder().rig);
  return reference;
}

std::vector<Pose> bend_sweep(const Rig& rig, double last_deg, double step_deg) {
  std::vector<Pose> poses;
  for (const Frame& f :
       rotation_sweep("bend", rig.skeleton, 1, Vec3::UnitZ(), angle_sweep(0.0, last_deg, step_deg))
           .frames)
    poses.push_back(f.pose);
  return poses;
}

TEST(ElasticReference, TetrahedralisesTheCylinderWithCoresOnBothBones) {
  const ElasticReference& reference = tiny_reference();
  EXPECT_GT(reference.tet_count(), 100u);
  EXPECT_GT(reference.core_vertex_count(), 0u);
  EXPECT_LT(reference.core_vertex_count(), reference.tet_vertex_count());
}

TEST(ElasticReference, ReproducesARigidMotionOfTheWholeSkeletonExactly) {
  const Rig& rig = tiny_cylinder().rig;
  Pose pose = Pose::identity(rig.skeleton.bone_count());
  pose.local[0] = Eigen::Translation3d(0.3, -0.2, 0.5) *
                  Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, -0.5).normalized());
  const std::vector<ElasticFrame> frames = tiny_reference().solve(std::vector<Pose>{pose});
  ASSERT_EQ(frames.size(), 1u);
  const Mat34 motion = rig.skeleton.skinning_matrices(pose)[0];
  double worst = 0.0;
  for (std::size_t v = 0; v < rig.bind_mesh.vertex_count(); ++v)
    worst = std::max(worst, (frames[0].positions[v] -
                             motion * rig.bind_mesh.positions[v].homogeneous())
                                .norm());
  EXPECT_LT(worst, 1e-9);
  EXPECT_TRUE(frames[0].converged);
  EXPECT_EQ(frames[0].inverted_tets, 0u);
}

TEST(ElasticReference, BendKeepsVolumeWithinOnePercentAndNoTetInverts) {
  const Rig& rig = tiny_cylinder().rig;
  const FrameValidator validator(rig);
  const std::vector<Pose> poses = bend_sweep(rig, 150.0, 10.0);
  const std::vector<ElasticFrame> frames = tiny_reference().solve(poses);
  ASSERT_EQ(frames.size(), poses.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const FrameMetrics m = validator.measure(poses[f], frames[f].positions);
    std::cout << "[ ELASTIC  ] " << 10 * f << " deg: volume " << *m.volume_ratio.value
              << ", self-intersections " << *m.self_intersections.value << ", joint "
              << *m.joint_min_distance_ratio.value << ", iterations " << frames[f].iterations
              << ", residual " << frames[f].residual << ", inverted " << frames[f].inverted_tets
              << "\n";
    EXPECT_TRUE(frames[f].converged) << 10 * f << " degrees";
    EXPECT_EQ(frames[f].inverted_tets, 0u) << 10 * f << " degrees";
    EXPECT_NEAR(*m.volume_ratio.value, 1.0, 0.01) << 10 * f << " degrees";
  }
}

}  // namespace
}  // namespace ccm::validators

namespace ccm::validators {
namespace {
// TEMPORARY: tuning harness (env CCM_TUNE=1).
TEST(ElasticTune, Sweep) {
  if (!std::getenv("CCM_TUNE")) GTEST_SKIP();
  auto env = [](const char* n, double d) { const char* v = std::getenv(n); return v ? std::atof(v) : d; };
  ElasticOptions o;
  o.volume_weight = env("VW", o.volume_weight);
  o.max_iterations = static_cast<unsigned>(env("IT", 300));
  o.tolerance = env("TOL", o.tolerance);
  o.cell_size = env("CS", o.cell_size);
  o.core_fraction = env("CF", o.core_fraction);
  o.core_taper = env("CT", o.core_taper);
  o.max_step_deg = env("STEP", o.max_step_deg);
  o.contact_reach = env("CR", o.contact_reach);
  o.joint_core_fraction = env("JC", o.joint_core_fraction);
  CylinderParams p;
  p.rings = static_cast<int>(env("RINGS", 24));
  p.segments = static_cast<int>(env("SEGS", 16));
  const Scene scene = make_cylinder_scene(p);
  const Rig& rig = scene.rig;
  const ElasticReference reference(rig, o);
  std::cout << "tets " << reference.tet_count() << " verts " << reference.tet_vertex_count()
            << " core " << reference.core_vertex_count() << "\n";
  const FrameValidator validator(rig);
  std::vector<Pose> poses;
  for (const Frame& f : rotation_sweep("bend", rig.skeleton, 1, Vec3::UnitZ(), angle_sweep(0.0, env("LAST", 150), 10.0)).frames) poses.push_back(f.pose);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<ElasticFrame> frames = reference.solve(poses);
  std::cout << "solve s " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << "\n";
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const FrameMetrics m = validator.measure(poses[f], frames[f].positions);
    std::vector<Vec3> dq(rig.bind_mesh.vertex_count());
    DualQuaternionSkinning(rig).deform(poses[f], dq);
    std::cout << "dqs joint " << *validator.measure(poses[f], dq).joint_min_distance_ratio.value << "  ";
    std::cout << 10 * f << " vol " << *m.volume_ratio.value << " si " << *m.self_intersections.value
              << " joint " << *m.joint_min_distance_ratio.value << " it " << frames[f].iterations
              << " res " << frames[f].residual << " inv " << frames[f].inverted_tets << "\n";
    const Vec3 c = rig.skeleton.skinning_matrices(poses[f])[0] * rig.joints[0].centre.homogeneous();
    std::size_t best = 0;
    for (std::size_t v = 0; v < frames[f].positions.size(); ++v)
      if ((frames[f].positions[v] - c).norm() < (frames[f].positions[best] - c).norm()) best = v;
    std::cout << "   nearest v " << best << " bind " << rig.bind_mesh.positions[best].transpose()
              << " now " << frames[f].positions[best].transpose() << " d "
              << (frames[f].positions[best] - c).norm() << "\n";
  }
}
}  // namespace
}  // namespace ccm::validators
