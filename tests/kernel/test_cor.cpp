// Optimized Centers of Rotation (issue 28): the centres, a hand-computed strip, rigid motion,
// twist and bend volumes, determinism.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <bit>
#include <ccm/core/errors.hpp>
#include <ccm/deform/cor.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cmath>
#include <cstdio>

#include "rig_fixtures.hpp"
#include "skinning_test_helpers.hpp"

namespace ccm {
namespace {

using testing::enclosed_volume;
using testing::max_distance;

using testing::strip_rig;

TEST(CorCenters, StripByHand) {
  // The triangle's mean weights are (1 + 0 + 0.5) / 3 = 0.5 on both bones, so it is similar
  // to v2 (s > 0) and, being the only element, p*_2 is its centroid (1, 1/3, 0) exactly.
  // v0 and v1 have one influence: no centre (their bind positions).
  const Rig rig = strip_rig();
  const CenterOfRotationSkinning cor(rig);
  const CorCenters& c = cor.centers();
  EXPECT_EQ(c.multi_influence_vertices, 1u);
  EXPECT_EQ(c.distinct_rows, 1u);
  EXPECT_LT((c.centers[2] - Vec3(1, 1.0 / 3.0, 0)).norm(), 1e-15);
  EXPECT_EQ(c.centers[0], rig.bind_mesh.positions[0]);
  EXPECT_EQ(c.centers[1], rig.bind_mesh.positions[1]);
}

TEST(CorSkinning, StripBentNinetyDegreesByHand) {
  // Bone b turns 90 degrees about +z through the joint: S_b x = (1,0,0) + Rz90 (x - (1,0,0)).
  //   v0' = v0 = (0, 0, 0);  v1' = (1,0,0) + Rz90 (1,0,0) = (1, 1, 0).
  //   v2: q = normalise(0.5 q_id + 0.5 q_90) is the 45-degree turn about +z;
  //       v2 - p* = (0, 2/3, 0), R45 of it = (-sqrt2/3, sqrt2/3, 0);
  //       M p* = 0.5 p* + 0.5 S_b p* = 0.5 (1, 1/3, 0) + 0.5 (2/3, 0, 0) = (5/6, 1/6, 0);
  //       v2' = (5/6 - sqrt2/3, 1/6 + sqrt2/3, 0)   (LBS would give (0.5, 0.5, 0)).
  const Rig rig = strip_rig();
  const CenterOfRotationSkinning cor(rig);
  const auto out = testing::run(cor, rig, testing::bend(rig, 90.0));
  const double r2 = std::sqrt(2.0);
  EXPECT_LT((out[0] - Vec3(0, 0, 0)).norm(), 1e-15);
  EXPECT_LT((out[1] - Vec3(1, 1, 0)).norm(), 1e-15);
  EXPECT_LT((out[2] - Vec3(5.0 / 6.0 - r2 / 3.0, 1.0 / 6.0 + r2 / 3.0, 0)).norm(), 1e-15);
}

TEST(CorCenters, SimilarityIsTheSumOverBonePairs) {
  // Two bones: s = wp0 wp1 wv0 wv1 exp(-(wp0 wv1 - wp1 wv0)^2 / sigma^2).
  const std::vector<Influence> p{{0, 0.3}, {1, 0.7}}, v{{0, 0.4}, {1, 0.6}};
  const double d = 0.3 * 0.6 - 0.7 * 0.4;
  EXPECT_DOUBLE_EQ(cor_similarity(p, v, 0.1), 0.3 * 0.7 * 0.4 * 0.6 * std::exp(-d * d / 0.01));
  // No shared pair: zero.
  const std::vector<Influence> other{{0, 0.5}, {2, 0.5}};
  EXPECT_EQ(cor_similarity(p, other, 0.1), 0.0);
}

TEST(CorCenters, BucketsGiveTheBruteForceIntegral) {
  // The fast path (distinct rows, pair buckets, cutoff) against the O(V x T) sum of the
  // paper on a small cylinder.
  const Scene scene = make_cylinder_scene({.rings = 16, .segments = 8});
  const Rig& rig = scene.rig;
  const CorCenters fast = compute_cor_centers(rig.bind_mesh, rig.weights, {});
  EXPECT_LT(fast.distinct_rows, fast.multi_influence_vertices);
  EXPECT_GT(fast.terms_below_cutoff, 0u);
  const auto& pos = rig.bind_mesh.positions;
  for (std::size_t v = 0; v < pos.size(); ++v) {
    if (rig.weights.of(v).size() < 2) continue;
    Vec3 num = Vec3::Zero();
    double den = 0.0;
    for (const Triangle& t : rig.bind_mesh.triangles) {
      std::vector<Influence> mean{{0, 0.0}, {1, 0.0}};
      for (const std::uint32_t corner : t)
        for (const Influence& i : rig.weights.of(corner)) mean[i.bone].weight += i.weight / 3.0;
      const double area = 0.5 * (pos[t[1]] - pos[t[0]]).cross(pos[t[2]] - pos[t[0]]).norm();
      const double s = cor_similarity(rig.weights.of(v), mean, 0.1) * area;
      num += s * (pos[t[0]] + pos[t[1]] + pos[t[2]]) / 3.0;
      den += s;
    }
    ASSERT_LT((fast.centers[v] - num / den).norm(), 1e-12) << v;
  }
}

TEST(CorCenters, SubdivisionRefinesOnlyWhereWeightsJump) {
  const Scene scene = make_cylinder_scene({.rings = 16, .segments = 8});
  const Rig& rig = scene.rig;
  const CorCenters plain = compute_cor_centers(rig.bind_mesh, rig.weights, {});
  const CorCenters fine =
      compute_cor_centers(rig.bind_mesh, rig.weights, {.subdivision_threshold = 0.05});
  EXPECT_EQ(plain.integration_elements, rig.bind_mesh.triangle_count());
  EXPECT_GT(fine.integration_elements, plain.integration_elements);
  // The refined integral moves centres a little, along the axis (the limb is symmetric).
  for (std::size_t v = 0; v < fine.centers.size(); ++v) {
    EXPECT_LT((fine.centers[v] - plain.centers[v]).norm(), 0.2) << v;
    EXPECT_LT(std::hypot(fine.centers[v].y(), fine.centers[v].z()),
              std::hypot(rig.bind_mesh.positions[v].y(), rig.bind_mesh.positions[v].z()) + 1e-9);
  }
}

TEST(CorCenters, RejectsBadSettingsByName) {
  const Rig rig = strip_rig();
  try {
    CenterOfRotationSkinning bad(rig, {.sigma = 0.0});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sigma"), std::string::npos);
  }
  EXPECT_THROW(CenterOfRotationSkinning(rig, {.subdivision_threshold = -1.0}), InputError);
}

TEST(CorSkinning, RigidBoneIsLbsExactly) {
  // All vertices on one bone: the bone's matrix, as LBS (to 1e-12).
  Rig rig = testing::joint_ring_rig();
  rig.weights = SkinWeights::from_lists({{{1, 1.0}}, {{1, 1.0}}, {{1, 1.0}}}, 2,
                                        WeightPolicy::kStrict, "rigid");
  const CenterOfRotationSkinning cor(rig);
  const LinearBlendSkinning lbs(rig);
  Pose pose = testing::bend(rig, 70.0);
  pose.local[0] =
      Affine(Eigen::Translation3d(0.2, 0.5, -1) * Eigen::AngleAxisd(0.4, Vec3::UnitY()));
  EXPECT_LT(max_distance(testing::run(cor, rig, pose), testing::run(lbs, rig, pose)), 1e-12);
}

TEST(CorSkinning, SameRigidMotionOfEveryBoneIsExact) {
  // Every bone moved by the same rigid motion: blended vertices too move rigidly, since
  // R(v - p*) + (R p* + t) = R v + t whatever the centre.
  const Scene scene = make_cylinder_scene({.rings = 24, .segments = 16});
  const Rig& rig = scene.rig;
  const CenterOfRotationSkinning cor(rig);
  Pose pose = Pose::identity(2);
  const Affine motion =
      Eigen::Translation3d(0.3, -1.0, 2.0) * Eigen::AngleAxisd(2.5, Vec3(1, -1, 0.5).normalized());
  pose.local[0] = motion;
  const auto out = testing::run(cor, rig, pose);
  for (std::size_t v = 0; v < out.size(); ++v)
    ASSERT_LT((out[v] - motion * rig.bind_mesh.positions[v]).norm(), 1e-12) << v;
}

TEST(CorSkinning, TwistKeepsVolumeLikeDqs) {
  // The arm's wrist twist to 180 degrees (the candy wrapper): CoR within 0.5 % of DQS's
  // volume at every frame, while LBS loses more than 1 %.
  const Scene scene = make_arm_scene({.rings = 48, .segments = 24});
  const Rig& rig = scene.rig;
  const CenterOfRotationSkinning cor(rig);
  const DualQuaternionSkinning dqs(rig);
  const LinearBlendSkinning lbs(rig);
  const double rest = enclosed_volume(rig.bind_mesh.positions, rig.bind_mesh.triangles);
  const Animation* twist = scene.find_animation("twist");
  ASSERT_NE(twist, nullptr);
  double lbs_worst = 0.0;
  for (const Frame& frame : twist->frames) {
    const double vc = enclosed_volume(testing::run(cor, rig, frame.pose), rig.bind_mesh.triangles);
    const double vd = enclosed_volume(testing::run(dqs, rig, frame.pose), rig.bind_mesh.triangles);
    const double vl = enclosed_volume(testing::run(lbs, rig, frame.pose), rig.bind_mesh.triangles);
    EXPECT_LT(std::abs(vc - vd) / vd, 0.005) << frame.angle_deg;
    lbs_worst = std::max(lbs_worst, std::abs(vl / rest - 1.0));
  }
  EXPECT_GT(lbs_worst, 0.01);
}

TEST(CorSkinning, BendKeepsVolumeBetterThanLbsAndBulgesLessThanDqs) {
  // The cylinder bent 90 and 150 degrees: volume within 3 % of the rest (LBS loses more), and
  // the outer elbow (the largest distance from the bones' axes on the -y side) no farther out
  // than DQS's.
  const Scene scene = make_cylinder_scene({.rings = 64, .segments = 24});
  const Rig& rig = scene.rig;
  const CenterOfRotationSkinning cor(rig);
  const DualQuaternionSkinning dqs(rig);
  const LinearBlendSkinning lbs(rig);
  const double rest = enclosed_volume(rig.bind_mesh.positions, rig.bind_mesh.triangles);
  for (const double deg : {90.0, 150.0}) {
    const Pose pose = testing::bend(rig, deg);
    const auto c = testing::run(cor, rig, pose);
    const auto d = testing::run(dqs, rig, pose);
    const auto l = testing::run(lbs, rig, pose);
    const double vc = enclosed_volume(c, rig.bind_mesh.triangles) / rest;
    const double vl = enclosed_volume(l, rig.bind_mesh.triangles) / rest;
    EXPECT_LT(std::abs(vc - 1.0), 0.03) << deg;
    EXPECT_LT(std::abs(vc - 1.0), std::abs(vl - 1.0)) << deg;
    // The joint sits at (2, 0, 0) and the outer side is -y: the bulge is the largest
    // distance from the joint of a blended vertex on that side.
    auto outer = [&](const std::vector<Vec3>& p) {
      double r = 0.0;
      for (std::size_t v = 0; v < p.size(); ++v) {
        const Vec3& b = rig.bind_mesh.positions[v];
        if (std::abs(b.x() - 2.0) < 0.1 && b.y() < 0.0)
          r = std::max(r, (p[v] - Vec3(2, 0, 0)).norm());
      }
      return r;
    };
    std::printf("bend %g: outer elbow cor %.6f dqs %.6f lbs %.6f; volume cor %.6f lbs %.6f\n", deg,
                outer(c), outer(d), outer(l), vc, vl);
    EXPECT_LE(outer(c), outer(d) + 1e-9) << deg;
  }
}

TEST(CorSkinning, OneAndTwoThreadsGiveTheSameBits) {
  const Scene scene = make_cylinder_scene({.rings = 64, .segments = 48});
  const Rig& rig = scene.rig;
  const Pose pose = testing::bend(rig, 120.0);
  auto run_with = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const CenterOfRotationSkinning cor(rig);
    return testing::run(cor, rig, pose);
  };
  const auto one = run_with(1), two = run_with(2);
  for (std::size_t v = 0; v < one.size(); ++v)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(one[v][k]), std::bit_cast<std::uint64_t>(two[v][k]));
}

}  // namespace
}  // namespace ccm
