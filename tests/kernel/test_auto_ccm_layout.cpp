// Automatic CCM set-up (DESIGN.md section 3, "Chains") and the geodesic distances it uses.
//
// As in test_ccm.cpp, the elbow sample is the DQS deformation at 90 degrees: a deterministic
// stand-in for the ARAP reference that kernel tests cannot link.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/deform/ccm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/io/mesh_topology.hpp>
#include <ccm/rigging/auto_ccm_layout.hpp>
#include <ccm/rigging/geodesic_distance.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cmath>
#include <set>

#include "rig_fixtures.hpp"

namespace ccm {
namespace {

using testing::bend;
using testing::run;

// A wide blend zone (several free rings), where automatic chains have work to do; set here
// so that the tests do not move with the generator's defaults.
CylinderParams small_cylinder() {
  CylinderParams p;
  p.rings = 24;
  p.segments = 16;
  p.blend_half_width = 0.5;
  return p;
}

double max_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

double volume_of(const Mesh& bind, const std::vector<Vec3>& positions) {
  Mesh m = bind;
  m.positions = positions;
  return signed_volume(m);
}

// The generated cylinder with its hand labels thrown away and the automatic layout instead.
Rig unlabelled_cylinder(const AutoLayoutOptions& options, WarningLog* warnings,
                        AutoLayoutSummary* summary) {
  Rig rig = make_cylinder_scene(small_cylinder()).rig;
  rig.layout = CcmLayout{};
  rig.layout =
      build_auto_ccm_layout(rig.bind_mesh, rig.weights, options, rig.name, warnings, summary);
  validate_rig(rig);
  return rig;
}

TEST(GeodesicDistance, FollowsTheEdgesOfATubeColumn) {
  const CylinderParams p = small_cylinder();
  const Rig rig = make_cylinder_scene(p).rig;
  const MeshEdgeGraph graph(rig.bind_mesh);
  const std::uint32_t source = 3;  // ring 0, segment 3
  const GeodesicField field = geodesic_distance(graph, {source});
  const double dx = p.length / (p.rings - 1);
  for (int i = 0; i < p.rings; ++i) {
    const auto v = static_cast<std::uint32_t>(i * p.segments + 3);
    EXPECT_NEAR(field.distance[v], i * dx, 1e-12) << "ring " << i;
    const auto path = field.path_to_source(v);
    ASSERT_EQ(path.size(), static_cast<std::size_t>(i + 1));
    for (std::size_t k = 0; k < path.size(); ++k)
      EXPECT_EQ(path[k] % p.segments, 3u) << "the shortest path stays on its column";
    EXPECT_EQ(field.nearest_source[v], source);
  }
}

TEST(GeodesicDistance, UnreachableVerticesStayInfinite) {
  Mesh two;
  two.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}};
  two.triangles = {{0, 1, 2}, {3, 4, 5}};
  const GeodesicField field = geodesic_distance(MeshEdgeGraph(two), {0});
  EXPECT_NEAR(field.distance[1], 1.0, 1e-15);
  EXPECT_FALSE(field.reached(4));
  EXPECT_TRUE(std::isinf(field.distance[4]));
  EXPECT_TRUE(field.path_to_source(4).empty());
}

TEST(AutoCcmLayout, FindsClusterRegionsAndChainsOnTheUnlabelledCylinder) {
  WarningLog warnings;
  AutoLayoutSummary summary;
  const Rig rig = unlabelled_cylinder({}, &warnings, &summary);
  const CylinderParams p = small_cylinder();
  const CcmLayout& layout = rig.layout;
  EXPECT_EQ(summary.lbs_fallback, 0u);
  EXPECT_EQ(warnings.count("ccm_lbs_fallback"), 0u);
  EXPECT_GT(summary.free_vertices, 0u);
  EXPECT_EQ(summary.cluster_vertices + summary.free_vertices, rig.bind_mesh.vertex_count());
  // Clusters where one bone reaches 0.99 (LBS only where LBS is right); the joint region
  // free, with no interior knots by default.
  std::size_t blend_knots = 0;
  for (std::size_t v = 0; v < rig.bind_mesh.vertex_count(); ++v) {
    const bool dominated = rig.weights.dominant(v).weight >= 0.99;
    if (dominated) {
      EXPECT_EQ(layout.kind[v], ClusterKind::kLbs) << v;
    }
    if (!dominated && layout.kind[v] != ClusterKind::kFree) ++blend_knots;
  }
  EXPECT_EQ(blend_knots, summary.interior_knots);
  EXPECT_EQ(summary.interior_knots, 0u);
  // One chain per column, along the column, from a knot to a knot, with outer knots.
  EXPECT_EQ(layout.chains.size(), static_cast<std::size_t>(p.segments));
  std::set<std::uint32_t> on_chain;
  for (const SplineChain& chain : layout.chains) {
    ASSERT_GE(chain.vertices.size(), 4u);
    EXPECT_NE(layout.kind[chain.vertices.front()], ClusterKind::kFree);
    EXPECT_NE(layout.kind[chain.vertices.back()], ClusterKind::kFree);
    const std::uint32_t column = chain.vertices.front() % p.segments;
    for (std::size_t k = 0; k < chain.vertices.size(); ++k) {
      const std::uint32_t v = chain.vertices[k];
      EXPECT_EQ(v % p.segments, column);
      if (k > 0) {
        EXPECT_GT(rig.bind_mesh.positions[v].x(),
                  rig.bind_mesh.positions[chain.vertices[k - 1]].x());
      }
      if (layout.kind[v] == ClusterKind::kFree) on_chain.insert(v);
    }
  }
  EXPECT_EQ(on_chain.size(), summary.free_vertices);
}

// With the non-uniform Catmull-Rom tangents: with the paper's eq. 1 the spline cuts the
// elbow's corner on this cylinder whatever the layout (test_ccm.cpp shows it by hand).
TEST(AutoCcmLayout, ReproducesTheBindPoseAndLosesLessVolumeThanLbs) {
  const Rig rig = unlabelled_cylinder({}, nullptr, nullptr);
  CcmParams params;
  params.tangent_rule = TangentRule::kNonUniform;
  const ControlClusterMethod ccm(rig, params, {});
  EXPECT_EQ(ccm.warnings().total(), 0u);
  EXPECT_GT(ccm.spline_vertices(), 0u);
  const auto rest = run(ccm, rig, Pose::identity(rig.skeleton.bone_count()));
  EXPECT_LT(max_distance(rest, rig.bind_mesh.positions), 1e-12);
  const LinearBlendSkinning lbs(rig);
  const double v0 = signed_volume(rig.bind_mesh);
  for (const double deg : {90.0, 120.0}) {
    const double lbs_ratio = volume_of(rig.bind_mesh, run(lbs, rig, bend(rig, deg))) / v0;
    const double ccm_ratio = volume_of(rig.bind_mesh, run(ccm, rig, bend(rig, deg))) / v0;
    RecordProperty(fmt::format("volume_ratio_lbs_{}", deg), std::to_string(lbs_ratio));
    RecordProperty(fmt::format("volume_ratio_ccm_{}", deg), std::to_string(ccm_ratio));
    EXPECT_GT(ccm_ratio, lbs_ratio) << deg << " degrees";
    EXPECT_LT(std::abs(1.0 - ccm_ratio), std::abs(1.0 - lbs_ratio)) << deg << " degrees";
  }
}

// The generator's cluster groups handed over as user groups, with the dominance rule off.
AutoLayoutOptions generator_groups(const Rig& labelled) {
  AutoLayoutOptions options;
  options.dominance_threshold = 2.0;
  options.interior_knots = 0;
  const CcmLayout& layout = labelled.layout;
  for (const ClusterKind kind :
       {ClusterKind::kLbs, ClusterKind::kSample, ClusterKind::kProcedural}) {
    UserClusterGroup g;
    g.name = to_string(kind);
    g.kind = kind;
    for (std::uint32_t v = 0; v < layout.kind.size(); ++v)
      if (layout.kind[v] == kind) {
        g.vertices.push_back(v);
        if (kind == ClusterKind::kProcedural)
          g.procedural_weights.push_back(layout.procedural_weight[v]);
      }
    if (kind == ClusterKind::kProcedural) g.procedural_joint = layout.procedural_joint;
    options.groups.push_back(g);
  }
  return options;
}

TEST(AutoCcmLayout, GeneratorGroupsAsUserGroupsMatchTheHandLabelledCcm) {
  // With its chains round the sample rings: the automatic layout walks the same ones.
  const Rig labelled = make_cylinder_scene(small_cylinder()).rig;
  Rig automatic = labelled;
  AutoLayoutSummary summary;
  automatic.layout =
      build_auto_ccm_layout(automatic.bind_mesh, automatic.weights, generator_groups(labelled),
                            "cylinder", nullptr, &summary);
  EXPECT_EQ(automatic.layout.kind, labelled.layout.kind);
  EXPECT_EQ(automatic.layout.procedural_weight, labelled.layout.procedural_weight);
  EXPECT_EQ(summary.lbs_fallback, 0u);
  EXPECT_EQ(summary.ring_chains, 2u);
  std::size_t ring_chains = 0;
  for (const SplineChain& chain : automatic.layout.chains)
    if (chain.derived_end_knots > 0) {
      ++ring_chains;
      // Round one ring: every vertex on the ring of the sample vertex it passes through.
      const std::uint32_t ring = chain.vertices.front() / small_cylinder().segments;
      for (const std::uint32_t v : chain.vertices)
        EXPECT_EQ(v / small_cylinder().segments, ring) << v;
    }
  EXPECT_EQ(ring_chains, 2u);
  const DualQuaternionSkinning dqs(labelled);
  const std::vector<ShapeSample> samples{
      {bend(labelled, 90), run(dqs, labelled, bend(labelled, 90))}};
  const ControlClusterMethod by_hand(labelled, {}, samples);
  const ControlClusterMethod built(automatic, {}, samples);
  EXPECT_EQ(built.warnings().total(), 0u);
  EXPECT_EQ(built.spline_vertices(), by_hand.spline_vertices());
  for (const double deg : {0.0, 30.0, 90.0, 120.0, 150.0})
    EXPECT_LT(max_distance(run(built, automatic, bend(automatic, deg)),
                           run(by_hand, labelled, bend(labelled, deg))),
              1e-6)
        << deg << " degrees";
}

TEST(AutoCcmLayout, WeightPaintGroupAndUnreachableVertices) {
  Rig rig = make_cylinder_scene(small_cylinder()).rig;
  // A stray triangle far from the tube: no cluster region can be reached from it.
  const auto first = static_cast<std::uint32_t>(rig.bind_mesh.vertex_count());
  for (const Vec3& p : {Vec3(10, 0, 0), Vec3(11, 0, 0), Vec3(10, 1, 0)})
    rig.bind_mesh.positions.push_back(p);
  rig.bind_mesh.triangles.push_back({first, first + 1, first + 2});
  std::vector<std::vector<Influence>> w;
  for (std::size_t v = 0; v < first; ++v)
    w.emplace_back(rig.weights.of(v).begin(), rig.weights.of(v).end());
  for (int k = 0; k < 3; ++k) w.push_back({{0, 0.5}, {1, 0.5}});
  rig.weights = SkinWeights::from_lists(w, 2, WeightPolicy::kStrict, "stray");

  AutoLayoutOptions options;
  options.interior_knots = 0;  // the few free rings left between the regions stay free
  UserClusterGroup paint;
  paint.name = "painted";
  paint.kind = ClusterKind::kLbs;
  paint.bone = 1;
  paint.min_weight = 0.6;  // the lower bone's side of the blend zone becomes a cluster
  options.groups.push_back(paint);
  WarningLog warnings;
  AutoLayoutSummary summary;
  const CcmLayout layout =
      build_auto_ccm_layout(rig.bind_mesh, rig.weights, options, "stray", &warnings, &summary);
  EXPECT_EQ(summary.lbs_fallback, 3u);
  EXPECT_EQ(warnings.count("ccm_lbs_fallback"), 3u);
  for (std::uint32_t v = first; v < first + 3; ++v) EXPECT_EQ(layout.kind[v], ClusterKind::kLbs);
  for (std::uint32_t v = 0; v < first; ++v) {
    double lower = 0.0;
    for (const Influence& inf : rig.weights.of(v))
      if (inf.bone == 1) lower = inf.weight;
    if (lower >= 0.6) {
      EXPECT_EQ(layout.kind[v], ClusterKind::kLbs) << v;
    }
  }
  EXPECT_GT(summary.free_vertices, 0u);

  options.groups.front().vertices = {first + 100};
  EXPECT_THROW(build_auto_ccm_layout(rig.bind_mesh, rig.weights, options, "stray"), InputError);
}

}  // namespace
}  // namespace ccm
