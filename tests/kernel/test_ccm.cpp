// The Control Cluster Method: cluster groups, free vertices on cardinal splines.
//
// The elbow sample of the paper comes from an ARAP reference shape made in validators/
// (CGAL), which kernel tests cannot link. As a deterministic stand-in the sample here is the
// DQS deformation at 90 degrees (it keeps the inner elbow from collapsing, as a sculpt would).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <ccm/core/errors.hpp>
#include <ccm/core/vertex_normals.hpp>
#include <ccm/deform/blend_collapse.hpp>
#include <ccm/deform/ccm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/deform/psd.hpp>
#include <ccm/io/mesh_topology.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cmath>
#include <limits>

#include "rig_fixtures.hpp"

namespace ccm {
namespace {

using testing::bend;
using testing::run;

std::vector<ShapeSample> elbow_sample(const Rig& rig) {
  const DualQuaternionSkinning dqs(rig);
  return {{bend(rig, 90), run(dqs, rig, bend(rig, 90))}};
}

double max_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

bool all_finite(const std::vector<Vec3>& p) {
  for (const Vec3& x : p)
    if (!x.allFinite()) return false;
  return true;
}

CylinderParams small_cylinder() {
  CylinderParams p;
  p.rings = 24;
  p.segments = 16;
  return p;
}

TEST(Ccm, ReproducesTheBindPoseOnTheDefaultCylinderAndArm) {
  for (const Scene& scene : {make_cylinder_scene(), make_arm_scene()}) {
    const Rig& rig = scene.rig;
    const ControlClusterMethod ccm(rig, {}, elbow_sample(rig));
    EXPECT_EQ(ccm.name(), "ccm");
    EXPECT_GT(ccm.spline_vertices(), 0u) << scene.name;
    EXPECT_EQ(ccm.warnings().total(), 0u) << scene.name;
    const auto out = run(ccm, rig, Pose::identity(rig.skeleton.bone_count()));
    EXPECT_LT(max_distance(out, rig.bind_mesh.positions), 1e-6) << scene.name;
  }
}

TEST(Ccm, SampleVerticesAreTheSampleCluster) {
  const Scene scene = make_cylinder_scene();
  const ControlClusterMethod ccm(scene.rig, {}, elbow_sample(scene.rig));
  EXPECT_EQ(ccm.sample_vertices(), 4u);
  EXPECT_EQ(ccm.sample_vertices(), scene.rig.layout.count(ClusterKind::kSample));
}

TEST(Ccm, ClusterVerticesSitWhereTheirGroupsDeformerPutsThem) {
  const Scene scene = make_cylinder_scene(small_cylinder());
  const Rig& rig = scene.rig;
  CcmParams params;
  params.sample_blend = SampleBlend::kPoseSpaceRbf;
  const auto samples = elbow_sample(rig);
  const ControlClusterMethod ccm(rig, params, samples);
  const LinearBlendSkinning lbs(rig);
  const PoseSpaceDeformation psd(rig, samples, PsdParams{params.sample_rbf_width_deg});
  const std::vector<Vec3> normals = vertex_normals(rig.bind_mesh);
  for (const double deg : {30.0, 60.0, 90.0, 140.0}) {
    const Pose pose = bend(rig, deg);
    const auto c = run(ccm, rig, pose), l = run(lbs, rig, pose), p = run(psd, rig, pose);
    const double s = std::clamp(deg / params.bulge_full_angle_deg, 0.0, 1.0);
    const double push = params.bulge_amplitude * rig.limb_radius * s * s * (3.0 - 2.0 * s);
    std::size_t procedural = 0;
    for (std::size_t v = 0; v < c.size(); ++v) switch (rig.layout.kind[v]) {
        case ClusterKind::kLbs:
          EXPECT_EQ(c[v], l[v]) << "LBS vertex " << v;
          break;
        case ClusterKind::kSample:
          // Under the RBF blend the sample cluster is PSD restricted to its vertices.
          EXPECT_LT((c[v] - p[v]).norm(), 1e-12) << "sample vertex " << v;
          if (deg == 90.0) {
            EXPECT_LT((c[v] - samples[0].positions[v]).norm(), 1e-9);
          }
          break;
        case ClusterKind::kProcedural: {
          // The biceps lies on the upper bone, which does not move: the bulge is along the
          // bind normal, by amplitude * profile * smoothstep(angle / full angle).
          const Vec3 expected = l[v] + push * rig.layout.procedural_weight[v] * normals[v];
          EXPECT_LT((c[v] - expected).norm(), 1e-12) << "procedural vertex " << v;
          ++procedural;
          break;
        }
        case ClusterKind::kFree:
          break;
      }
    EXPECT_GT(procedural, 0u);
  }
}

// The default sample blend with the paper's world-space splines: a sample vertex is its LBS
// position plus the sample's correction, turned with the vertex's DQS rotation and scaled by
// how far LBS collapses it now against at the sample (never past the sample itself). So it
// is LBS at the bind pose, the sample at 90 degrees, a fraction (1 - cos 15) / (1 - cos 45)
// of the sample's correction at 30 degrees on a vertex half-way along the hinge, and the
// whole correction past 90.
TEST(Ccm, TheCollapseBlendScalesTheSampleByTheVertexsLbsCollapse) {
  const Scene scene = make_cylinder_scene(small_cylinder());
  const Rig& rig = scene.rig;
  ASSERT_EQ(CcmParams{}.sample_blend, SampleBlend::kCollapse);
  const auto samples = elbow_sample(rig);
  CcmParams world;
  world.spline_frame = SplineFrame::kWorld;
  const ControlClusterMethod ccm(rig, world, samples);
  EXPECT_EQ(ccm.warnings().total(), 0u);
  const LinearBlendSkinning lbs(rig);
  const DualQuaternionSkinning dqs(rig);
  const auto lbs90 = run(lbs, rig, bend(rig, 90));
  const auto collapse_at = [&](std::uint32_t v, double deg) {
    return blend_collapse(rig.weights.of(v), rig.skeleton.skinning_matrices(bend(rig, deg)));
  };
  std::size_t sampled = 0;
  for (std::uint32_t v = 0; v < rig.layout.kind.size(); ++v) {
    if (rig.layout.kind[v] != ClusterKind::kSample) continue;
    ++sampled;
    const double sample_correction = (samples[0].positions[v] - lbs90[v]).norm();
    ASSERT_GT(sample_correction, 1e-3 * rig.limb_radius) << "vertex " << v;
    for (const double deg : {0.0, 10.0, 30.0, 60.0, 90.0, 120.0, 150.0}) {
      const Pose pose = bend(rig, deg);
      const auto c = run(ccm, rig, pose), l = run(lbs, rig, pose), d = run(dqs, rig, pose);
      const double scale = std::min(1.0, collapse_at(v, deg) / collapse_at(v, 90));
      EXPECT_NEAR((c[v] - l[v]).norm(), scale * sample_correction, 1e-12)
          << "vertex " << v << " at " << deg;
      if (deg == 0.0) {
        EXPECT_EQ(c[v], rig.bind_mesh.positions[v]);
      }
      if (deg == 90.0) {
        EXPECT_LT((c[v] - samples[0].positions[v]).norm(), 1e-12);
      }
      // The sample is DQS at 90 degrees; up to 90 the blend tracks DQS, where the RBF's 0.36
      // of the sample at 30 degrees put the vertex three times as far out as DQS.
      if (deg > 0.0 && deg < 90.0) {
        EXPECT_LT((c[v] - d[v]).norm(), 0.25 * (l[v] - d[v]).norm())
            << "vertex " << v << " at " << deg;
      }
    }
  }
  EXPECT_EQ(sampled, 4u);
  // On this cylinder the sample vertices sit on the joint (weights 1/2), where the collapse
  // is the hinge's 1 - cos(theta / 2).
  const std::uint32_t v = static_cast<std::uint32_t>(
      std::find(rig.layout.kind.begin(), rig.layout.kind.end(), ClusterKind::kSample) -
      rig.layout.kind.begin());
  EXPECT_NEAR(collapse_at(v, 30) / collapse_at(v, 90),
              (1 - std::cos(M_PI / 12)) / (1 - std::cos(M_PI / 4)), 0.02);
}

// In the bones' frame (the default) the sample's correction is what the sculpt adds to that
// frame's own shape, DQS's, scaled the same way. A DQS sculpt therefore adds nothing at any
// angle, and a sculpt pushed further out at 90 degrees adds its push, scaled by the collapse.
TEST(Ccm, InTheBoneFrameTheSampleCorrectsOverDqs) {
  const Scene scene = make_cylinder_scene(small_cylinder());
  const Rig& rig = scene.rig;
  ASSERT_EQ(CcmParams{}.spline_frame, SplineFrame::kBone);
  const DualQuaternionSkinning dqs(rig);
  std::vector<ShapeSample> pushed = elbow_sample(rig);
  const Vec3 push(0.0, 0.05, 0.0);
  for (std::uint32_t v = 0; v < rig.layout.kind.size(); ++v)
    if (rig.layout.kind[v] == ClusterKind::kSample) pushed[0].positions[v] += push;
  const ControlClusterMethod plain(rig, {}, elbow_sample(rig)), sculpted(rig, {}, pushed);
  std::size_t sampled = 0;
  for (std::uint32_t v = 0; v < rig.layout.kind.size(); ++v) {
    if (rig.layout.kind[v] != ClusterKind::kSample) continue;
    ++sampled;
    for (const double deg : {0.0, 30.0, 90.0, 150.0}) {
      const Pose pose = bend(rig, deg);
      EXPECT_LT((run(plain, rig, pose)[v] - run(dqs, rig, pose)[v]).norm(), 1e-9) << deg;
      const double scale = std::min(
          1.0,
          blend_collapse(rig.weights.of(v), rig.skeleton.skinning_matrices(pose)) /
              blend_collapse(rig.weights.of(v), rig.skeleton.skinning_matrices(bend(rig, 90))));
      EXPECT_NEAR((run(sculpted, rig, pose)[v] - run(dqs, rig, pose)[v]).norm(),
                  scale * push.norm(), 1e-9)
          << deg;
    }
  }
  EXPECT_EQ(sampled, 4u);
}

TEST(Ccm, RigidMotionOfTheRootIsRigidMotionOfTheMesh) {
  // Both tangent rules: the default is kNonUniform, so the second set must be eq. 1's.
  CcmParams paper;
  paper.tangent_rule = TangentRule::kPaper;
  ASSERT_NE(CcmParams{}.tangent_rule, paper.tangent_rule);
  for (const Scene& scene : {make_cylinder_scene(small_cylinder()), make_arm_scene()})
    for (const CcmParams& params : {CcmParams{}, paper}) {
      const Rig& rig = scene.rig;
      const ControlClusterMethod ccm(rig, params, elbow_sample(rig));
      const Affine motion = Eigen::Translation3d(0.3, -1.2, 2.0) *
                            Eigen::AngleAxisd(1.1, Vec3(0.2, 1.0, -0.4).normalized());
      for (const double deg : {0.0, 50.0, 120.0}) {
        Pose pose = bend(rig, deg);
        const auto before = run(ccm, rig, pose);
        pose.local[0] = motion * pose.local[0];
        const auto after = run(ccm, rig, pose);
        double worst = 0.0;
        for (std::size_t v = 0; v < before.size(); ++v)
          worst = std::max(worst, (motion * before[v] - after[v]).norm());
        EXPECT_LT(worst, 1e-6) << scene.name << " at " << deg;
      }
    }
}

TEST(Ccm, CoincidentKnotsAndOneSidedChainsGiveFiniteCountedResults) {
  Scene scene = make_cylinder_scene(small_cylinder());
  Rig& rig = scene.rig;
  // Chain 0: make its first two interior knots coincide.
  const auto& chain0 = rig.layout.chains[0].vertices;
  std::vector<std::uint32_t> knots;
  for (const auto v : chain0)
    if (rig.layout.kind[v] != ClusterKind::kFree) knots.push_back(v);
  ASSERT_GE(knots.size(), 3u);
  rig.bind_mesh.positions[knots[2]] = rig.bind_mesh.positions[knots[1]];
  // Chain 1: its first ring vertex becomes free, so the free run after it has no knot before.
  rig.layout.kind[rig.layout.chains[1].vertices[0]] = ClusterKind::kFree;
  for (const double alpha : {0.0, 0.5, 1.0})
    for (const TangentRule rule : {TangentRule::kPaper, TangentRule::kNonUniform}) {
      CcmParams params;
      params.alpha = alpha;
      params.tangent_rule = rule;
      const ControlClusterMethod ccm(rig, params, elbow_sample(rig));
      EXPECT_GT(ccm.warnings().count("ccm_coincident_knots"), 0u);
      EXPECT_GT(ccm.warnings().count("ccm_free_vertex_without_knot"), 0u);
      EXPECT_GT(ccm.warnings().count("ccm_free_vertex_lbs_fallback"), 0u);
      for (const double deg : {0.0, 45.0, 90.0, 179.0, 180.0})
        EXPECT_TRUE(all_finite(run(ccm, rig, bend(rig, deg)))) << alpha << " " << deg;
    }
}

double volume_ratio(const Deformer& d, const Rig& rig, double deg) {
  Mesh m = rig.bind_mesh;
  m.positions = run(d, rig, bend(rig, deg));
  return signed_volume(m) / signed_volume(rig.bind_mesh);
}

// The default cylinder's layout has no knot inside its 16-ring blend zone except the four
// sample vertices, so 46 of its 48 chains span the whole elbow with one segment, whose eq. 1
// tangents point across the corner: the spline cuts it and CCM loses more volume than LBS
// (0.881 vs 0.967 at 90 degrees). This test pins that fact, so a change of layout or of the
// spline that alters it is noticed and the README's numbers get updated.
// The acceptance property: on the default cylinder CCM keeps volume better than LBS.
TEST(Ccm, KeepsVolumeBetterThanLbsOnTheDefaultCylinder) {
  const Scene scene = make_cylinder_scene();
  const Rig& rig = scene.rig;
  const ControlClusterMethod ccm(rig, {}, elbow_sample(rig));
  const LinearBlendSkinning lbs(rig);
  for (const double deg : {90.0, 120.0}) {
    const double c = volume_ratio(ccm, rig, deg), l = volume_ratio(lbs, rig, deg);
    EXPECT_LT(std::abs(c - 1.0), std::abs(l - 1.0)) << deg << ": ccm " << c << " lbs " << l;
  }
}

// Why the default tangent rule is not eq. 1 as printed: on the uneven knots around the joint
// the paper's symmetric secant tilts the tangents across the elbow and the splines cut the
// corner, keeping less volume than the non-uniform rule. If this stops holding, revisit the
// default in CcmParams.
// Measured on the paper's world-space splines through knot rings in the blend zone, where the
// knots are uneven (in the bone frame every chain is nearly its bind shape).
TEST(Ccm, PaperTangentsKeepLessVolumeThanNonUniformOnUnevenKnots) {
  CylinderParams blend_rings;
  blend_rings.layout.knot_rule = KnotRule::kBlendRings;
  const Scene scene = make_cylinder_scene(blend_rings);
  const Rig& rig = scene.rig;
  CcmParams world;
  world.spline_frame = SplineFrame::kWorld;
  CcmParams paper = world;
  paper.tangent_rule = TangentRule::kPaper;
  const ControlClusterMethod ccm_paper(rig, paper, elbow_sample(rig));
  const ControlClusterMethod ccm(rig, world, elbow_sample(rig));
  for (const double deg : {90.0, 120.0, 150.0})
    EXPECT_LT(volume_ratio(ccm_paper, rig, deg), volume_ratio(ccm, rig, deg)) << deg;
}

// A one-bone strip whose only free vertex off its chain is the last one bound: the offset
// frame must still be applied to it (the flag deciding whether any vertex needs one is
// taken over all free vertices).
TEST(Ccm, TheLastFreeVertexGetsItsOffsetFrame) {
  Rig rig;
  rig.name = "strip";
  rig.bind_mesh.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(3, 0, 0), Vec3(2, 0.3, 0)};
  rig.bind_mesh.triangles = {{0, 1, 3}, {1, 2, 3}};
  rig.skeleton = Skeleton({Bone{"root", -1, Affine::Identity()}});
  rig.weights = SkinWeights::from_lists({{{0, 1.0}}, {{0, 1.0}}, {{0, 1.0}}, {{0, 1.0}}}, 1,
                                        WeightPolicy::kStrict, "strip");
  rig.layout.kind = {ClusterKind::kLbs, ClusterKind::kFree, ClusterKind::kLbs, ClusterKind::kFree};
  rig.layout.chains = {SplineChain{{0, 1, 3, 2}}};
  // World-space splines: in the bones' frame these rigid-knot chains need no frame at all.
  CcmParams world;
  world.spline_frame = SplineFrame::kWorld;
  const ControlClusterMethod ccm(rig, world, {});
  ASSERT_EQ(ccm.spline_vertices(), 2u);
  Pose pose = Pose::identity(1);
  const Affine motion =
      Eigen::Translation3d(0.5, 1.0, -2.0) * Eigen::AngleAxisd(1.2, Vec3::UnitZ());
  pose.local[0] = motion;
  const auto out = run(ccm, rig, pose);
  for (std::size_t v = 0; v < out.size(); ++v)
    EXPECT_LT((out[v] - motion * rig.bind_mesh.positions[v]).norm(), 1e-9) << "vertex " << v;
}

TEST(Ccm, SameNumbersWhateverTheThreadCount) {
  const Scene scene = make_arm_scene();
  const Rig& rig = scene.rig;
  const ControlClusterMethod ccm(rig, {}, elbow_sample(rig));
  const Pose pose = bend(rig, 110);
  std::vector<Vec3> serial;
  {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    serial = run(ccm, rig, pose);
  }
  const auto parallel = run(ccm, rig, pose);
  for (std::size_t v = 0; v < serial.size(); ++v) ASSERT_EQ(serial[v], parallel[v]) << v;
}

TEST(Ccm, TheCollapseBlendTakesOneSampleAndLeavesSeveralToTheRbf) {
  const Scene scene = make_cylinder_scene(small_cylinder());
  const Rig& rig = scene.rig;
  const DualQuaternionSkinning dqs(rig);
  std::vector<ShapeSample> two;
  for (const double deg : {60.0, 120.0})
    two.push_back({bend(rig, deg), run(dqs, rig, bend(rig, deg))});
  CcmParams rbf;
  rbf.sample_blend = SampleBlend::kPoseSpaceRbf;
  const ControlClusterMethod by_default(rig, {}, two), by_rbf(rig, rbf, two);
  EXPECT_EQ(by_default.warnings().count("ccm_sample_collapse_needs_one_sample"), 1u);
  EXPECT_EQ(by_rbf.warnings().total(), 0u);
  for (const double deg : {30.0, 100.0})
    EXPECT_EQ(run(by_default, rig, bend(rig, deg)), run(by_rbf, rig, bend(rig, deg)));
}

TEST(Ccm, SampleBlendNamesRoundTrip) {
  for (const SampleBlend b : {SampleBlend::kCollapse, SampleBlend::kPoseSpaceRbf})
    EXPECT_EQ(sample_blend_from_string(to_string(b)), b);
  EXPECT_FALSE(sample_blend_from_string("gaussian").has_value());
}

TEST(Ccm, WithoutSamplesTheSampleClusterFallsBackToLbsWithAWarning) {
  const Scene scene = make_cylinder_scene(small_cylinder());
  const ControlClusterMethod ccm(scene.rig, {}, {});
  EXPECT_EQ(ccm.warnings().count("ccm_sample_cluster_without_samples"), 1u);
  EXPECT_TRUE(all_finite(run(ccm, scene.rig, bend(scene.rig, 100))));
}

TEST(Ccm, RejectsBadParametersAndRigsWithoutLayout) {
  Scene scene = make_cylinder_scene(small_cylinder());
  for (const auto& mutate : std::vector<void (*)(CcmParams&)>{
           [](CcmParams& p) { p.alpha = 2.0; }, [](CcmParams& p) { p.tension = 1.5; },
           [](CcmParams& p) { p.bulge_full_angle_deg = 0.0; },
           [](CcmParams& p) { p.bulge_amplitude = NAN; }}) {
    CcmParams p;
    mutate(p);
    EXPECT_THROW(ControlClusterMethod(scene.rig, p, {}), InputError);
  }
  scene.rig.layout = CcmLayout{};
  EXPECT_THROW(ControlClusterMethod(scene.rig, {}, {}), InputError);
}

}  // namespace
}  // namespace ccm

namespace ccm {
namespace {

// ---- Issue 15: the paper's groups where the paper puts them; bone-frame chains. ----

// Bulge off: the paper's Fig. 2 comparison has none, and the targets are stated without it.
CcmParams no_bulge(SplineFrame frame = SplineFrame::kBone) {
  CcmParams p;
  p.bulge_amplitude = 0.0;
  p.spline_frame = frame;
  return p;
}

std::vector<ShapeSample> psd_samples(const Rig& rig) {
  const DualQuaternionSkinning dqs(rig);
  std::vector<ShapeSample> samples;
  for (const double deg : {45.0, 90.0, 135.0})
    samples.push_back({bend(rig, deg), run(dqs, rig, bend(rig, deg))});
  return samples;
}

double volume_at(const Deformer& d, const Rig& rig, const Pose& pose) {
  Mesh m = rig.bind_mesh;
  m.positions = run(d, rig, pose);
  return signed_volume(m) / signed_volume(rig.bind_mesh);
}

// The smallest distance from the first joint's (deformed) centre to a vertex, over the bind
// radius: the "collapsing elbow" figure.
double joint_distance(const Deformer& d, const Rig& rig, double deg) {
  const Pose pose = bend(rig, deg);
  const auto p = run(d, rig, pose);
  const Joint& joint = rig.joints.front();
  const Mat34 m = rig.skeleton.skinning_matrices(pose)[joint.parent_bone];
  const Vec3 centre = m.leftCols<3>() * joint.centre + m.col(3);
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& x : p) best = std::min(best, (x - centre).norm());
  return best / joint.bind_radius;
}

Pose wrist_twist(const Rig& rig, double deg) {
  Pose p = Pose::identity(rig.skeleton.bone_count());
  p.local[2] = Affine(Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitX()));
  return p;
}

// The smallest distance to the limb's axis (x) of the vertices in the wrist's blend zone:
// a chain pulled through the axis by a twist shows here.
double wrist_axis_distance(const Deformer& d, const Rig& rig, double deg) {
  const auto p = run(d, rig, wrist_twist(rig, deg));
  const Joint& wrist = rig.joints.at(1);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < p.size(); ++v)
    if (std::abs(rig.bind_mesh.positions[v].x() - wrist.centre.x()) < wrist.region_half_width)
      best = std::min(best, std::hypot(p[v].y(), p[v].z()));
  return best;
}

TEST(CcmLayoutRules, LbsKnotsOnlyWhereOneBoneAllButOwnsTheVertex) {
  for (const KnotRule rule : {KnotRule::kRigid, KnotRule::kBlendRings}) {
    CylinderParams p = small_cylinder();
    p.layout.knot_rule = rule;
    const Rig rig = make_cylinder_scene(p).rig;
    std::size_t soft_knots = 0, free_in_zone = 0;
    for (std::size_t v = 0; v < rig.bind_mesh.vertex_count(); ++v) {
      const bool owned = rig.weights.dominant(v).weight >= 0.99;
      if (rig.layout.kind[v] == ClusterKind::kLbs && !owned) ++soft_knots;
      if (rig.layout.kind[v] == ClusterKind::kFree && !owned) ++free_in_zone;
    }
    if (rule == KnotRule::kRigid) {
      EXPECT_EQ(soft_knots, 0u) << "an LBS knot inside the blend zone collapses like LBS";
      EXPECT_GT(free_in_zone, 0u);
    } else {
      EXPECT_GT(soft_knots, 0u) << "the ablation keeps knot rings through the blend zone";
    }
  }
  // The sample's neighbours along its columns are free, so the column chains carry it.
  const CylinderParams p = small_cylinder();
  const Rig rig = make_cylinder_scene(p).rig;
  for (std::uint32_t v = 0; v < rig.layout.kind.size(); ++v) {
    if (rig.layout.kind[v] != ClusterKind::kSample) continue;
    for (const int step : {-1, 1}) {
      const auto neighbour = static_cast<std::uint32_t>(v + step * p.segments);
      if (rig.layout.kind[neighbour] == ClusterKind::kSample) continue;
      EXPECT_EQ(rig.layout.kind[neighbour], ClusterKind::kFree) << "column neighbour of " << v;
    }
  }
}

TEST(CcmLayoutRules, NamesRoundTrip) {
  for (const KnotRule r : {KnotRule::kRigid, KnotRule::kBlendRings})
    EXPECT_EQ(knot_rule_from_string(to_string(r)), r);
  for (const SplineFrame f : {SplineFrame::kBone, SplineFrame::kWorld})
    EXPECT_EQ(spline_frame_from_string(to_string(f)), f);
  EXPECT_FALSE(knot_rule_from_string("rings").has_value());
  EXPECT_FALSE(spline_frame_from_string("local").has_value());
}

// Targets: volume within 1 % of bind through 120 degrees, and as PSD's: within 0.5 % of it
// through 90 degrees, where its samples (45, 90, 135) hold it, and never more than 0.5 %
// further from bind than PSD at any angle (past its samples PSD's RBF loses volume itself:
// 0.985 at 150 degrees on the default cylinder, 1.004 at 120; docs/ccm.md). The joint
// collapses less than under LBS from 30 degrees.
TEST(Ccm, KeepsTheVolumeOfPsdAndCollapsesLessThanLbs) {
  for (const Scene& scene : {make_cylinder_scene(), make_arm_scene()}) {
    const Rig& rig = scene.rig;
    const ControlClusterMethod ccm(rig, no_bulge(), elbow_sample(rig));
    EXPECT_EQ(ccm.warnings().total(), 0u) << scene.name;
    const PoseSpaceDeformation psd(rig, psd_samples(rig));
    const LinearBlendSkinning lbs(rig);
    for (const double deg : {30.0, 60.0, 90.0, 120.0, 150.0}) {
      const double c = volume_at(ccm, rig, bend(rig, deg));
      const double p = volume_at(psd, rig, bend(rig, deg));
      if (deg <= 120.0) {
        EXPECT_LT(std::abs(c - 1.0), 0.01) << scene.name << " " << deg;
      }
      if (deg <= 90.0) {
        EXPECT_LT(std::abs(c - p), 0.005) << scene.name << " " << deg;
      }
      EXPECT_LT(std::abs(c - 1.0), std::abs(p - 1.0) + 0.005) << scene.name << " " << deg;
      EXPECT_GT(joint_distance(ccm, rig, deg), joint_distance(lbs, rig, deg))
          << scene.name << " " << deg;
    }
  }
}

// Target: under the wrist twist CCM keeps DQS's volume and no chain crosses the axis. The
// paper's world-space chains between rigid rings 180 degrees apart do cross it, which is
// what makes this check able to fail.
TEST(Ccm, BoneFrameChainsHoldTheWristTwist) {
  ArmParams small;
  small.rings = 64;
  small.segments = 24;
  const Scene scene = make_arm_scene(small);
  const Rig& rig = scene.rig;
  const ControlClusterMethod bone(rig, no_bulge(), elbow_sample(rig));
  const ControlClusterMethod world(rig, no_bulge(SplineFrame::kWorld), elbow_sample(rig));
  const DualQuaternionSkinning dqs(rig);
  for (const double deg : {45.0, 90.0, 135.0, 180.0}) {
    EXPECT_LT(std::abs(volume_at(bone, rig, wrist_twist(rig, deg)) -
                       volume_at(dqs, rig, wrist_twist(rig, deg))),
              0.005)
        << deg;
    EXPECT_GT(wrist_axis_distance(bone, rig, deg), 0.95 * wrist_axis_distance(dqs, rig, deg))
        << deg;
  }
  EXPECT_LT(wrist_axis_distance(world, rig, 180.0), 0.5 * wrist_axis_distance(dqs, rig, 180.0));
}

// The sample's correction reaches its neighbours along the limb (column chains) and round it
// (the chains round the sample rings), and nothing far away. The sculpt here is DQS's shape
// with the four sample vertices pushed further out, so it differs from the bone frame's own
// shape (a DQS sculpt would leave nothing to carry there: see docs/ccm.md).
TEST(Ccm, TheSampleCorrectionReachesItsNeighboursBothWays) {
  for (const int reach : {6, 0}) {
    CylinderParams p = small_cylinder();
    p.layout.ring_chain_reach = reach;
    const Rig rig = make_cylinder_scene(p).rig;
    std::vector<ShapeSample> sculpt = elbow_sample(rig);
    std::vector<std::uint32_t> sample;
    for (std::uint32_t v = 0; v < rig.layout.kind.size(); ++v)
      if (rig.layout.kind[v] == ClusterKind::kSample) sample.push_back(v);
    ASSERT_EQ(sample.size(), 4u);
    const Vec3 out_of_fold = (sculpt[0].positions[sample[0]] - Vec3(p.length / 2, 0, 0));
    for (const std::uint32_t v : sample)
      sculpt[0].positions[v] += 0.2 * p.radius * out_of_fold.normalized();
    const ControlClusterMethod with(rig, no_bulge(), sculpt);
    CcmLayout without_sample = rig.layout;
    for (ClusterKind& k : without_sample.kind)
      if (k == ClusterKind::kSample) k = ClusterKind::kFree;
    const ControlClusterMethod without(rig, no_bulge(), {}, without_sample);
    EXPECT_EQ(with.warnings().total(), 0u);
    EXPECT_EQ(without.warnings().total(), 0u);
    const auto a = run(with, rig, bend(rig, 90)), b = run(without, rig, bend(rig, 90));
    const std::uint32_t first = sample[0];           // lowest ring, lowest segment of the cluster
    const std::uint32_t along = first - p.segments;  // the next ring towards the shoulder
    const std::uint32_t round = first - 1;           // the next segment round the ring
    const std::uint32_t opposite = first + p.segments / 2;
    EXPECT_GT((a[along] - b[along]).norm(), 0.02 * p.radius);
    if (reach > 0) {
      EXPECT_GT((a[round] - b[round]).norm(), 0.02 * p.radius);
    } else {
      EXPECT_LT((a[round] - b[round]).norm(), 1e-9) << "column chains alone miss it";
    }
    EXPECT_LT((a[opposite] - b[opposite]).norm(), 1e-9);
  }
}

TEST(Ccm, BothFramesReproduceTheBindPoseAndStayRigid) {
  for (const Scene& scene : {make_cylinder_scene(small_cylinder()), make_arm_scene()})
    for (const SplineFrame frame : {SplineFrame::kBone, SplineFrame::kWorld}) {
      const Rig& rig = scene.rig;
      const ControlClusterMethod ccm(rig, no_bulge(frame), elbow_sample(rig));
      EXPECT_LT(max_distance(run(ccm, rig, Pose::identity(rig.skeleton.bone_count())),
                             rig.bind_mesh.positions),
                1e-9)
          << scene.name;
      const Affine motion = Eigen::Translation3d(-0.7, 0.4, 1.5) *
                            Eigen::AngleAxisd(2.1, Vec3(1, -0.3, 0.5).normalized());
      Pose pose = Pose::identity(rig.skeleton.bone_count());
      pose.local[0] = motion;
      const auto moved = run(ccm, rig, pose);
      for (std::size_t v = 0; v < moved.size(); ++v)
        ASSERT_LT((moved[v] - motion * rig.bind_mesh.positions[v]).norm(), 1e-9) << v;
    }
}

// A chain whose derived end knot is placed by another chain with derived ends cannot be
// ordered: it is skipped with a counted warning, and the result stays finite.
TEST(Ccm, ChainsEndingOnDerivedVerticesAreSkippedWithAWarning) {
  Scene scene = make_cylinder_scene(small_cylinder());
  Rig& rig = scene.rig;
  const CylinderParams p = small_cylinder();
  // Ring 2 is free and lies between knot rings 0 and 4: chain A round it, chain B from
  // inside A's run.
  const auto vid = [&](int i, int j) { return static_cast<std::uint32_t>(i * p.segments + j); };
  ASSERT_EQ(rig.layout.kind[vid(2, 0)], ClusterKind::kFree);
  SplineChain a, b;
  a.derived_end_knots = 2;  // knots 0, 1, 6, 7; places 2..5
  b.derived_end_knots = 1;  // knots 3 and 5, which A places
  for (int j = 0; j < 8; ++j) a.vertices.push_back(vid(2, j));
  for (int j = 3; j < 6; ++j) b.vertices.push_back(vid(2, j));
  rig.layout.chains.push_back(a);
  rig.layout.chains.push_back(b);
  for (const SplineFrame frame : {SplineFrame::kBone, SplineFrame::kWorld}) {
    const ControlClusterMethod ccm(rig, no_bulge(frame), elbow_sample(rig));
    EXPECT_EQ(ccm.warnings().count("ccm_chain_ends_on_derived_vertex"), 1u);
    EXPECT_TRUE(all_finite(run(ccm, rig, bend(rig, 120))));
    EXPECT_LT(max_distance(run(ccm, rig, Pose::identity(2)), rig.bind_mesh.positions), 1e-9);
  }
}

}  // namespace
}  // namespace ccm
