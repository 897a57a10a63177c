#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <ccm/core/skin_weights.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/validators/elastic_reference.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <set>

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

// Coarser tets than the default (0.4 limb radii): the same behaviour at a third of the cost.
ElasticOptions test_options() {
  ElasticOptions options;
  options.cell_size = 0.4;
  return options;
}

const ElasticReference& tiny_reference() {
  static const ElasticReference reference(tiny_cylinder().rig, test_options());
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
  const std::vector<std::size_t> sizes = reference.core_sizes();
  ASSERT_EQ(sizes.size(), 2u);  // one per bone: no joint core
  std::cout << "[ ELASTIC  ] " << reference.tet_count() << " tets, cores " << sizes[0] << " "
            << sizes[1] << "\n";
  for (const std::size_t size : sizes) EXPECT_GT(size, 3u);
}

// The anatomy: core vertices lie within 0.4 of the limb radius of their bone's axis (the x
// axis) and at least 0.6 joint radii from the joint along it, on their bone's side; skin
// vertices are never rigid; and the cores fill those bounds (the criterion is not vacuous).
TEST(ElasticReference, CoresAreThinAndStopShortOfTheJoint) {
  const Rig& rig = tiny_cylinder().rig;
  const ElasticReference& reference = tiny_reference();
  const std::vector<int> core = reference.core_of_tet_vertices();
  const std::vector<Vec3> X = reference.tet_vertices();
  ASSERT_EQ(core.size(), X.size());
  const Joint& joint = rig.joints.front();
  for (std::size_t v = 0; v < rig.bind_mesh.vertex_count(); ++v) EXPECT_EQ(core[v], -1) << v;
  double widest = 0.0, nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < X.size(); ++i) {
    if (core[i] < 0) continue;
    const double along = (X[i] - joint.centre).dot(joint.limb_axis);
    const double radial = (X[i] - joint.centre - along * joint.limb_axis).norm();
    // The local radius is the axis distance plus the depth to the nearest skin vertex,
    // which the 16-sided section puts up to 2 % beyond the true radius.
    EXPECT_LT(radial, 0.4 * 1.02 * rig.limb_radius) << i;
    EXPECT_GE(std::abs(along), 0.6 * joint.bind_radius) << i;
    EXPECT_EQ(core[i], along < 0.0 ? joint.parent_bone : joint.child_bone) << i;
    widest = std::max(widest, radial);
    nearest = std::min(nearest, std::abs(along));
  }
  std::cout << "[ ELASTIC  ] cores: widest " << widest / rig.limb_radius << " limb radii, nearest "
            << nearest / joint.bind_radius << " joint radii from the joint\n";
  EXPECT_GT(widest, 0.2 * rig.limb_radius);
  EXPECT_LT(nearest, 1.2 * joint.bind_radius);
}

// TetGen keeps the skin: every bind vertex is a tet vertex (its embedding is coordinate 1 at
// a corner that is the vertex itself), and the tets' boundary faces are exactly the bind
// mesh's triangles. Counted by brute force over the tets' faces.
TEST(ElasticReference, TheSkinIsTheTissuesOwnBoundary) {
  const Rig& rig = tiny_cylinder().rig;
  const ElasticReference& reference = tiny_reference();
  ASSERT_TRUE(reference.surface_is_tet_boundary());
  const std::vector<ElasticReference::Embedding> embedding = reference.surface_embedding();
  ASSERT_EQ(embedding.size(), rig.bind_mesh.vertex_count());
  for (std::size_t v = 0; v < embedding.size(); ++v) {
    int corner = -1;
    for (int k = 0; k < 4; ++k)
      if (embedding[v].coordinates[k] == 1.0) corner = k;
    ASSERT_GE(corner, 0) << v;
    EXPECT_EQ(embedding[v].tet[static_cast<std::size_t>(corner)], rig.bind_mesh.positions[v]) << v;
  }
  // Boundary faces: faces of exactly one tet, as sorted corner positions.
  using Face = std::array<std::array<double, 3>, 3>;
  const auto key = [](Vec3 a, Vec3 b, Vec3 c) {
    Face f{{{a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}, {c.x(), c.y(), c.z()}}};
    std::sort(f.begin(), f.end());
    return f;
  };
  std::map<Face, int> count;
  for (const auto& t : reference.rest_tets())
    for (int skip = 0; skip < 4; ++skip) {
      std::array<Vec3, 3> f;
      for (int k = 0, n = 0; k < 4; ++k)
        if (k != skip) f[static_cast<std::size_t>(n++)] = t[static_cast<std::size_t>(k)];
      ++count[key(f[0], f[1], f[2])];
    }
  std::set<Face> boundary;
  for (const auto& [face, n] : count)
    if (n == 1) boundary.insert(face);
  std::set<Face> skin;
  const auto& p = rig.bind_mesh.positions;
  for (const Triangle& t : rig.bind_mesh.triangles) skin.insert(key(p[t[0]], p[t[1]], p[t[2]]));
  EXPECT_EQ(boundary, skin);
}

// Without TetGen (not on the PATH) the reference still builds, on Mesh_3's tets with the
// skin embedded, and says so in a warning.
TEST(ElasticReference, WithoutTetgenFallsBackToMesh3WithAWarning) {
  const Rig& rig = tiny_cylinder().rig;
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);
  std::unique_ptr<ElasticReference> reference;
  try {
    reference = std::make_unique<ElasticReference>(rig, test_options());
  } catch (...) {
    ::setenv("PATH", path.c_str(), 1);
    throw;
  }
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_FALSE(reference->surface_is_tet_boundary());
  EXPECT_EQ(reference->warnings().count("reference_mesh_fallback"), 1u);
  const ElasticFrame frame = reference->solve(bend_sweep(rig, 30.0, 30.0)).back();
  EXPECT_TRUE(frame.converged);
  EXPECT_EQ(frame.inverted_tets, 0u);
}

// The hook runs while TetGen meshes: what it throws ends the construction (TetGen killed).
TEST(ElasticReference, TheHookStopsTheMeshing) {
  struct Stop {};
  int calls = 0;
  EXPECT_THROW(ElasticReference(tiny_cylinder().rig, test_options(),
                                [&] {
                                  ++calls;
                                  throw Stop{};
                                }),
               Stop);
  EXPECT_EQ(calls, 1);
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
    worst = std::max(
        worst, (frames[0].positions[v] - motion * rig.bind_mesh.positions[v].homogeneous()).norm());
  EXPECT_LT(worst, 1e-9);
  EXPECT_TRUE(frames[0].converged);
  EXPECT_EQ(frames[0].inverted_tets, 0u);
}

// A block of material under load: the child bone pulled away from the parent and pushed
// into it along the limb by 0.3 limb radii. LBS stretches the blend zone at constant section
// (volume changes by the displaced cross-section, about 3.75 % of this tube); the
// near-incompressible solve thins or thickens the free material instead.
TEST(ElasticReference, MaterialPulledOrPushedAlongTheLimbKeepsItsVolume) {
  const Rig& rig = tiny_cylinder().rig;
  const FrameValidator validator(rig);
  for (const double shift : {0.3, -0.3}) {
    Pose pose = Pose::identity(rig.skeleton.bone_count());
    pose.local[1] = Eigen::Translation3d(shift * rig.limb_radius, 0.0, 0.0);
    const ElasticFrame frame = tiny_reference().solve(std::vector<Pose>{pose}).front();
    std::vector<Vec3> lbs(rig.bind_mesh.vertex_count());
    LinearBlendSkinning(rig).deform(pose, lbs);
    const double reference_volume = *validator.measure(pose, frame.positions).volume_ratio.value;
    const double lbs_volume = *validator.measure(pose, lbs).volume_ratio.value;
    EXPECT_TRUE(frame.converged) << shift;
    EXPECT_EQ(frame.inverted_tets, 0u) << shift;
    EXPECT_NEAR(reference_volume, 1.0, 0.003) << shift;
    EXPECT_GT(std::abs(lbs_volume - 1.0), 0.02) << shift;  // the load is real
    std::cout << "[ ELASTIC  ] shift " << shift << ": reference volume " << reference_volume
              << ", LBS " << lbs_volume << "\n";
  }
  // The near-incompressibility does it: a compressible tissue (Poisson ratio 0.2) under the
  // same pull changes its volume several times as much.
  ElasticOptions compressible = test_options();
  compressible.poisson_ratio = 0.2;
  const ElasticReference soft(rig, compressible);
  Pose pull = Pose::identity(rig.skeleton.bone_count());
  pull.local[1] = Eigen::Translation3d(0.3 * rig.limb_radius, 0.0, 0.0);
  const double soft_volume =
      *validator.measure(pull, soft.solve(std::vector<Pose>{pull}).front().positions)
           .volume_ratio.value;
  const double stiff_volume =
      *validator.measure(pull, tiny_reference().solve(std::vector<Pose>{pull}).front().positions)
           .volume_ratio.value;
  std::cout << "[ ELASTIC  ] shift 0.3 with Poisson ratio 0.2: " << soft_volume << "\n";
  EXPECT_GT(soft_volume - 1.0, 3.0 * std::abs(stiff_volume - 1.0));
}

// An interrupted run must stop inside a sequence: the caller's hook runs before every load
// step and every Newton iteration, and what it throws ends the solve.
TEST(ElasticReference, TheHookRunsThroughTheSolveAndItsExceptionStopsIt) {
  const Rig& rig = tiny_cylinder().rig;
  const std::vector<Pose> poses = bend_sweep(rig, 60.0, 30.0);  // 0, 30, 60 degrees
  int calls = 0;
  const std::vector<ElasticFrame> frames = tiny_reference().solve(poses, [&] { ++calls; });
  ASSERT_EQ(frames.size(), 3u);
  unsigned iterations = 0;
  for (const ElasticFrame& frame : frames) iterations += frame.iterations;
  EXPECT_GT(iterations, 0u);
  // Every iteration (the converged last one included) and every load step (30 degrees is
  // three 10-degree steps at least).
  EXPECT_GE(calls, static_cast<int>(iterations) + 1 + 3 + 3);
  struct Stop {};
  const int last = calls;
  calls = 0;
  EXPECT_THROW(tiny_reference().solve(poses,
                                      [&] {
                                        if (++calls == last) throw Stop{};
                                      }),
               Stop);
  EXPECT_EQ(calls, last);
}

// The targets on a small cylinder, through 120 degrees: converged, volume within 1 %
// of bind, no inverted tet and no self-intersecting face pair (the inner elbow creases on the
// contact plane). The elbow has no bone (the cores stop 0.6 joint radii short of it), so it
// thins as a soft tube does: the joint's distance to the skin falls to about 0.45 of its
// bind radius at 120 degrees; it must not collapse. Past 120 degrees the soft segment kinks
// and Newton does not converge (docs/validators.md).
TEST(ElasticReference, BendTo120DegreesKeepsVolumeWithinOnePercentWithoutFoldingOrInverting) {
  const Rig& rig = tiny_cylinder().rig;
  const FrameValidator validator(rig);
  const std::vector<Pose> poses = bend_sweep(rig, 120.0, 10.0);
  const std::vector<ElasticFrame> frames = tiny_reference().solve(poses);
  ASSERT_EQ(frames.size(), poses.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const FrameMetrics m = validator.measure(poses[f], frames[f].positions);
    std::cout << "[ ELASTIC  ] " << 10 * f << " deg: volume " << *m.volume_ratio.value
              << ", self-intersections " << *m.self_intersections.value << ", joint "
              << *m.joint_min_distance_ratio.value << ", iterations " << frames[f].iterations
              << ", residual " << frames[f].residual << "\n";
    EXPECT_TRUE(frames[f].converged) << 10 * f << " degrees, residual " << frames[f].residual;
    EXPECT_LT(frames[f].residual, test_options().tolerance);
    EXPECT_EQ(frames[f].inverted_tets, 0u) << 10 * f << " degrees";
    EXPECT_NEAR(*m.volume_ratio.value, 1.0, 0.01) << 10 * f << " degrees";
    EXPECT_EQ(*m.self_intersections.value, 0.0) << 10 * f << " degrees";
    EXPECT_GT(*m.joint_min_distance_ratio.value, 0.4) << 10 * f << " degrees";
  }
}

// Surface vertices near the joint on the wrong side of the bisector plane of the two bones
// (by more than `slack` limb radii), child-side vertices on the parent side and vice versa.
std::size_t wrong_side(const Rig& rig, const Pose& pose, const std::vector<Vec3>& positions,
                       double slack) {
  const Joint& joint = rig.joints.front();
  const auto skinning = rig.skeleton.skinning_matrices(pose);
  const Vec3 dp = skinning[joint.parent_bone].leftCols<3>() * joint.limb_axis;
  const Vec3 dc = skinning[joint.child_bone].leftCols<3>() * joint.limb_axis;
  const Vec3 normal = (dp + dc).normalized();
  const Vec3 centre = skinning[joint.parent_bone] * joint.centre.homogeneous();
  std::size_t count = 0;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Vec3 bind = rig.bind_mesh.positions[v] - joint.centre;
    if (bind.norm() > 2.0 * (joint.bind_radius + joint.region_half_width)) continue;
    const double side = bind.dot(joint.limb_axis) > 0.0 ? 1.0 : -1.0;
    if (side * (positions[v] - centre).dot(normal) < -slack * rig.limb_radius) ++count;
  }
  return count;
}

TEST(ElasticReference, ContactKeepsEachSideOfTheJointOnItsSideOfTheBisectorAt120Degrees) {
  const Rig& rig = tiny_cylinder().rig;
  const std::vector<Pose> poses = bend_sweep(rig, 120.0, 30.0);
  const ElasticFrame with = tiny_reference().solve(poses).back();
  EXPECT_EQ(wrong_side(rig, poses.back(), with.positions, 0.0), 0u);
  // The check itself can fail: the LBS elbow passes through the plane at 120 degrees.
  std::vector<Vec3> lbs(rig.bind_mesh.vertex_count());
  LinearBlendSkinning(rig).deform(poses.back(), lbs);
  EXPECT_GT(wrong_side(rig, poses.back(), lbs, 0.0), 0u);
}

TEST(ElasticReference, SameResultWhateverTheThreadCount) {
  const Rig& rig = tiny_cylinder().rig;
  const std::vector<Pose> poses = bend_sweep(rig, 60.0, 30.0);
  const std::vector<ElasticFrame> many = tiny_reference().solve(poses);
  std::vector<ElasticFrame> one;
  {
    const tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = ElasticReference(rig, test_options()).solve(poses);
  }
  for (std::size_t f = 0; f < poses.size(); ++f) {
    EXPECT_EQ(one[f].positions, many[f].positions) << f;
    EXPECT_EQ(one[f].iterations, many[f].iterations) << f;
  }
}

TEST(ElasticReference, SoftWeightsStillGetCoresFromTheBonesGeometry) {
  CylinderParams p;
  p.rings = 24;
  p.segments = 16;
  const Scene scene = ccm::testing::soft_weighted_cylinder(p);
  for (std::uint32_t v = 0; v < scene.rig.bind_mesh.vertex_count(); ++v)
    ASSERT_LT(scene.rig.weights.dominant(v).weight, 0.99);
  const ElasticReference reference(scene.rig, test_options());
  EXPECT_GT(reference.core_vertex_count(), 0u);
  const ElasticFrame frame = reference.solve(bend_sweep(scene.rig, 30.0, 30.0)).back();
  EXPECT_TRUE(frame.converged);
}

TEST(ElasticReference, AMeshWithoutABoneInsideIsAReferenceError) {
  Rig rig = tiny_cylinder().rig;
  // Move the skeleton far from the mesh: no tet vertex lies in any core.
  std::vector<Bone> bones = rig.skeleton.bones();
  bones[0].local_bind = Eigen::Translation3d(0.0, 50.0, 0.0) * bones[0].local_bind;
  rig.skeleton = Skeleton(bones);
  for (Joint& j : rig.joints) j.centre += Vec3(0.0, 50.0, 0.0);
  EXPECT_THROW(ElasticReference(rig, test_options()), ReferenceError);
}

}  // namespace
}  // namespace ccm::validators
