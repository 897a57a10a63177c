#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/validators/arap_reference.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <thread>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

using ccm::testing::small_cylinder;

TEST(ArapReference, ControlVerticesAreTheDominatedOnes) {
  const Rig& rig = small_cylinder().rig;
  const ArapReference arap(rig);
  ASSERT_FALSE(arap.control_vertices().empty());
  std::size_t expected = 0;
  for (std::uint32_t v = 0; v < rig.bind_mesh.vertex_count(); ++v)
    if (rig.weights.dominant(v).weight >= 0.99) ++expected;
  EXPECT_EQ(arap.control_vertices().size(), expected);
  EXPECT_LT(expected, rig.bind_mesh.vertex_count());  // the blend zone is solved
}

TEST(ArapReference, ConvergesOnTheCylinderAt90DegreesWithControlsRigid) {
  const Rig& rig = small_cylinder().rig;
  const ArapReference arap(rig);
  const Pose pose = ccm::testing::bend_pose(rig, 90.0);
  const ReferenceShape shape = arap.solve(pose);
  EXPECT_GT(shape.final_step_iterations, 1u);
  EXPECT_LE(shape.final_step_iterations, shape.iterations);
  EXPECT_TRUE(shape.converged) << shape.iterations << " iterations, last relative change "
                               << shape.final_energy_change;
  EXPECT_GT(shape.iterations, 1u);
  EXPECT_LT(shape.final_energy_change, ArapOptions{}.tolerance);
  std::cout << "[ ARAP     ] cylinder 32x24 at 90 deg: " << shape.iterations
            << " iterations, final relative energy change " << shape.final_energy_change
            << ", energy " << shape.final_energy << "\n";
  const auto skinning = rig.skeleton.skinning_matrices(pose);
  double worst = 0.0;
  for (std::size_t k = 0; k < arap.control_vertices().size(); ++k) {
    const std::uint32_t v = arap.control_vertices()[k];
    const Vec3 rigid = skinning[arap.control_bones()[k]] * rig.bind_mesh.positions[v].homogeneous();
    worst = std::max(worst, (shape.positions[v] - rigid).norm());
  }
  EXPECT_EQ(worst, 0.0);
  for (const Vec3& p : shape.positions) ASSERT_TRUE(p.allFinite());
}

TEST(ArapReference, MinimisesTheArapEnergyBelowLbsWithTheSameControls) {
  // With a blend zone no wider than the tube, the inner points of the two clamped rings meet
  // by 90 degrees, so every method keeping them rigid folds the inner elbow, ARAP included:
  // compare what ARAP minimises, not volume.
  Rig rig = small_cylinder().rig;
  const ArapReference arap(rig);
  const LinearBlendSkinning lbs(rig);
  for (const double angle : {30.0, 90.0}) {
    const Pose pose = ccm::testing::bend_pose(rig, angle);
    const ReferenceShape shape = arap.solve(pose);
    const double lbs_energy = arap.energy(ccm::testing::deformed(lbs, rig, pose));
    EXPECT_LT(shape.final_energy, lbs_energy) << angle << " degrees";
    EXPECT_NEAR(arap.energy(shape.positions), shape.final_energy, 1e-12 * lbs_energy);
  }
  EXPECT_NEAR(arap.energy(rig.bind_mesh.positions), 0.0, 1e-20);
  // On a wide elbow at 30 degrees, before the clamped rings meet, the reference is clean.
  const Rig& wide = ccm::testing::wide_elbow_cylinder().rig;
  const ArapReference wide_arap(wide);
  const FrameValidator validator(wide);
  const Pose p30 = ccm::testing::bend_pose(wide, 30.0);
  const FrameMetrics m = validator.measure(p30, wide_arap.solve(p30).positions);
  EXPECT_EQ(*m.self_intersections.value, 0.0);
  EXPECT_LT(*m.edge_strain_max.value, 0.5);
}

TEST(ArapReference, BindPoseIsReproducedAndSolvesAreCachedPerPose) {
  const Rig& rig = small_cylinder().rig;
  const ArapReference arap(rig);
  const ReferenceShape rest = arap.solve(Pose::identity(2));
  EXPECT_TRUE(rest.converged);
  double worst = 0.0;
  for (std::size_t v = 0; v < rest.positions.size(); ++v)
    worst = std::max(worst, (rest.positions[v] - rig.bind_mesh.positions[v]).norm());
  EXPECT_LT(worst, 1e-9);
  const Pose pose = ccm::testing::bend_pose(rig, 45.0);
  const ReferenceShape first = arap.solve(pose);
  EXPECT_EQ(arap.cached_poses(), 2u);
  // Solving another pose in between, and from another thread, changes nothing.
  ReferenceShape again;
  std::thread worker([&] {
    arap.solve(ccm::testing::bend_pose(rig, 30.0));
    again = arap.solve(pose);
  });
  worker.join();
  EXPECT_EQ(arap.cached_poses(), 3u);
  EXPECT_EQ(first.positions, again.positions);
  EXPECT_EQ(first.iterations, again.iterations);
}

TEST(ArapReference, SolvesTheSamePoseIdenticallyFromAFreshInstance) {
  const Rig& rig = small_cylinder().rig;
  const Pose pose = ccm::testing::bend_pose(rig, 60.0);
  const ArapReference a(rig);
  a.solve(ccm::testing::bend_pose(rig, 120.0));  // a different history
  const ArapReference b(rig);
  EXPECT_EQ(a.solve(pose).positions, b.solve(pose).positions);
}

TEST(ArapReference, SolvingNearTheFreeVerticesOnlyGivesTheWholeMeshSolution) {
  const Rig& rig = small_cylinder().rig;
  ArapOptions whole;
  whole.solve_near_free_vertices_only = false;
  whole.tolerance = 1e-10;  // both tight: what is compared is the minimiser, not the stopping
  ArapOptions near = whole;
  near.solve_near_free_vertices_only = true;
  const Pose pose = ccm::testing::bend_pose(rig, 90.0);
  const ReferenceShape a = ArapReference(rig, whole).solve(pose);
  const ReferenceShape b = ArapReference(rig, near).solve(pose);
  double worst = 0.0;
  for (std::size_t v = 0; v < a.positions.size(); ++v)
    worst = std::max(worst, (a.positions[v] - b.positions[v]).norm());
  EXPECT_LT(worst / rig.limb_radius, 1e-6);
  EXPECT_NEAR(a.final_energy, b.final_energy, 1e-6 * a.final_energy);
}

TEST(ArapReference, ComponentWithoutAControlVertexIsPinnedToLbsWithAWarning) {
  // The small cylinder plus a second, separate tube weighted half and half everywhere: ARAP
  // could move that tube anywhere (and the factorisation does not notice), so it is placed by
  // LBS and counted; the first tube is solved as if alone.
  const Rig& base = small_cylinder().rig;
  Rig rig = base;
  rig.name = "two-tubes";
  const auto offset = static_cast<std::uint32_t>(base.bind_mesh.vertex_count());
  for (const Vec3& p : base.bind_mesh.positions)
    rig.bind_mesh.positions.push_back(p + Vec3(0, 3, 0));
  for (const Triangle& t : base.bind_mesh.triangles)
    rig.bind_mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  std::vector<std::vector<Influence>> w;
  for (std::size_t v = 0; v < base.bind_mesh.vertex_count(); ++v)
    w.emplace_back(base.weights.of(v).begin(), base.weights.of(v).end());
  for (std::size_t v = 0; v < base.bind_mesh.vertex_count(); ++v) w.push_back({{0, 0.5}, {1, 0.5}});
  rig.weights = SkinWeights::from_lists(w, 2, WeightPolicy::kStrict, "two-tubes");
  rig.layout.kind.resize(rig.bind_mesh.vertex_count(), ClusterKind::kLbs);
  rig.layout.procedural_weight.resize(rig.bind_mesh.vertex_count(), 0.0);
  const ArapReference arap(rig);
  EXPECT_EQ(arap.warnings().count("arap_unanchored_component"), 1u);
  const Pose pose = ccm::testing::bend_pose(rig, 30.0);
  const ReferenceShape shape = arap.solve(pose);
  const std::vector<Vec3> lbs = ccm::testing::deformed(LinearBlendSkinning(rig), rig, pose);
  for (std::size_t v = offset; v < rig.bind_mesh.vertex_count(); ++v)
    ASSERT_LT((shape.positions[v] - lbs[v]).norm(), 1e-12) << "vertex " << v;
  const ReferenceShape alone = ArapReference(base).solve(pose);
  double worst = 0.0;
  for (std::size_t v = 0; v < offset; ++v)
    worst = std::max(worst, (shape.positions[v] - alone.positions[v]).norm());
  EXPECT_LT(worst, 1e-6);
}

TEST(ArapReference, RigWithoutDominatedVerticesIsRejectedByName) {
  Rig rig = small_cylinder().rig;
  ArapOptions options;
  options.dominance_threshold = 1.5;  // no weight reaches it
  try {
    const ArapReference arap(rig, options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cylinder"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ccm::validators
