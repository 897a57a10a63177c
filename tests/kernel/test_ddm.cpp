// Direct Delta Mush (issue 28): Omega by hand on a strip, LBS at lambda = 0, rigid motion,
// bend and twist volumes, a smoother joint than LBS, obtuse triangles, determinism, settings.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/SVD>
#include <bit>
#include <ccm/core/errors.hpp>
#include <ccm/deform/ddm.hpp>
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

Eigen::Matrix4d full(const DirectDeltaMush::OmegaEntry& e) {
  Eigen::Matrix4d m;
  m << e.moment[0], e.moment[1], e.moment[2], e.p[0], e.moment[1], e.moment[3], e.moment[4], e.p[1],
      e.moment[2], e.moment[4], e.moment[5], e.p[2], e.p[0], e.p[1], e.p[2], e.weight;
  return m;
}
Eigen::Matrix4d outer(const Vec3& u) {
  const Eigen::Vector4d h(u.x(), u.y(), u.z(), 1.0);
  return h * h.transpose();
}

TEST(DirectDeltaMush, StripOmegaByHand) {
  // Each corner has degree 2: D = 2 I, A = J - I (J all ones), so with lambda = 2 one step is
  //   (I + 2 D^-1 L)^-1 = (3 I - (J - I))^-1 = (4 I - J)^-1 = (I + J) / 4
  // (since (4 I - J)(I + J) = 4 I + 4 J - J - 3 J = 4 I): 1/2 on the diagonal, 1/4 off it.
  // With alpha = 0, Omega_ij = sum_k B_ik w_kj U_k, U_k = [u_k; 1][u_k; 1]^T:
  //   Omega_0a = 1/2 U_0 + 1/4 * 0 + 1/4 * 1/2 U_2 = 0.5 U_0 + 0.125 U_2   (weight 0.625)
  //   Omega_0b = 1/4 U_1 + 0.125 U_2                                      (weight 0.375)
  //   Omega_2a = 0.25 U_0 + 0.25 U_2,  Omega_2b = 0.25 U_1 + 0.25 U_2      (0.5 each)
  const Rig rig = strip_rig();
  const DirectDeltaMush ddm(
      rig, {.iterations = 1, .lambda = 2.0, .kappa = 0.0, .alpha = 0.0, .omega_threshold = 0.0});
  // The smoothing is an iteration stopped at a relative error of 1e-9 (ddm_bind.cpp).
  constexpr double kSmoothing = 1e-8;
  const auto& u = rig.bind_mesh.positions;
  ASSERT_EQ(ddm.omega(0).size(), 2u);
  ASSERT_EQ(ddm.omega(2).size(), 2u);
  EXPECT_LT((full(ddm.omega(0)[0]) - (0.5 * outer(u[0]) + 0.125 * outer(u[2]))).norm(), kSmoothing);
  EXPECT_LT((full(ddm.omega(0)[1]) - (0.25 * outer(u[1]) + 0.125 * outer(u[2]))).norm(),
            kSmoothing);
  EXPECT_LT((full(ddm.omega(2)[0]) - (0.25 * outer(u[0]) + 0.25 * outer(u[2]))).norm(), kSmoothing);
  EXPECT_LT((full(ddm.omega(2)[1]) - (0.25 * outer(u[1]) + 0.25 * outer(u[2]))).norm(), kSmoothing);

  // The frame from those matrices, with an SVD instead of the deformer's iteration: bone b
  // turned 60 degrees about +y through the joint (out of the strip's plane, so Q - q p^T has
  // rank 2 and its nearest rotation is unique).
  Pose pose = Pose::identity(2);
  pose.local[1] = Affine(Eigen::AngleAxisd(M_PI / 3.0, Vec3::UnitY()));
  const std::vector<Mat34> s = rig.skeleton.skinning_matrices(pose);
  const auto out = testing::run(ddm, rig, pose);
  for (const std::size_t v : {std::size_t{0}, std::size_t{2}}) {
    Eigen::Matrix<double, 3, 4> qq = Eigen::Matrix<double, 3, 4>::Zero();
    Eigen::Vector4d sum_bottom = Eigen::Vector4d::Zero();
    for (const auto& e : ddm.omega(v)) {
      qq += s[e.bone] * full(e);
      sum_bottom += full(e).row(3).transpose();
    }
    const Vec3 p = sum_bottom.head<3>(), q = qq.col(3);
    const Eigen::Matrix3d c = qq.leftCols<3>() - q * p.transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(c, Eigen::ComputeFullU | Eigen::ComputeFullV);
    ASSERT_GT(svd.singularValues()[1], 1e-3 * svd.singularValues()[0]);
    Eigen::Matrix3d uu = svd.matrixU();
    if ((uu * svd.matrixV().transpose()).determinant() < 0.0) uu.col(2) = -uu.col(2);
    const Eigen::Matrix3d r = uu * svd.matrixV().transpose();
    const Vec3 expected = r * u[v] + (q - r * p);
    EXPECT_LT((out[v] - expected).norm(), 1e-12) << v;
  }
}

TEST(DirectDeltaMush, LambdaZeroIsLbs) {
  // B = I: p_i = u_i and q_i = LBS(u_i), so v' = R (u - p) + q = LBS whatever R is.
  const Scene scene = make_cylinder_scene({.rings = 24, .segments = 16});
  const Rig& rig = scene.rig;
  const DirectDeltaMush ddm(rig, {.iterations = 3, .lambda = 0.0, .kappa = 0.0, .alpha = 0.5});
  const LinearBlendSkinning lbs(rig);
  for (const double deg : {45.0, 150.0}) {
    const Pose pose = testing::bend(rig, deg);
    EXPECT_LT(max_distance(testing::run(ddm, rig, pose), testing::run(lbs, rig, pose)), 1e-12)
        << deg;
  }
}

TEST(DirectDeltaMush, BindPoseAndRigidMotionAreExact) {
  const Scene scene = make_cylinder_scene({.rings = 32, .segments = 16});
  const Rig& rig = scene.rig;
  const DirectDeltaMush ddm(rig);
  EXPECT_GT(ddm.blended_vertices(), 0u);
  EXPECT_LT(max_distance(testing::run(ddm, rig, Pose::identity(2)), rig.bind_mesh.positions),
            1e-12);
  Pose pose = Pose::identity(2);
  const Affine motion =
      Eigen::Translation3d(0.3, -1.0, 2.0) * Eigen::AngleAxisd(2.5, Vec3(1, -1, 0.5).normalized());
  pose.local[0] = motion;
  const auto out = testing::run(ddm, rig, pose);
  for (std::size_t v = 0; v < out.size(); ++v)
    ASSERT_LT((out[v] - motion * rig.bind_mesh.positions[v]).norm(), 1e-12) << v;
}

TEST(DirectDeltaMush, BendAndTwistVolumesWithinBounds) {
  // DDM is not volume preserving (nor does its paper claim it): the bounds are what the
  // defaults measure with a margin, so that a broken fit or smoothing (which moves volume by
  // tens of percent, or explodes) fails.
  const auto report = [](const char* what, double deg, double ddm, double lbs) {
    std::printf("%s %g: volume ratio ddm %.5f lbs %.5f\n", what, deg, ddm, lbs);
  };
  {
    const Scene scene = make_cylinder_scene({.rings = 64, .segments = 24});
    const Rig& rig = scene.rig;
    const DirectDeltaMush ddm(rig);
    const LinearBlendSkinning lbs(rig);
    const double rest = enclosed_volume(rig.bind_mesh.positions, rig.bind_mesh.triangles);
    for (const double deg : {90.0, 150.0}) {
      const Pose pose = testing::bend(rig, deg);
      const double vd = enclosed_volume(testing::run(ddm, rig, pose), rig.bind_mesh.triangles);
      const double vl = enclosed_volume(testing::run(lbs, rig, pose), rig.bind_mesh.triangles);
      report("cylinder bend", deg, vd / rest, vl / rest);
      EXPECT_LT(std::abs(vd / rest - 1.0), deg < 100.0 ? 0.04 : 0.07) << deg;
    }
  }
  {
    const Scene scene = make_arm_scene({.rings = 48, .segments = 24});
    const Rig& rig = scene.rig;
    const DirectDeltaMush ddm(rig);
    const LinearBlendSkinning lbs(rig);
    const double rest = enclosed_volume(rig.bind_mesh.positions, rig.bind_mesh.triangles);
    const Frame& last = scene.find_animation("twist")->frames.back();
    const double vd = enclosed_volume(testing::run(ddm, rig, last.pose), rig.bind_mesh.triangles);
    const double vl = enclosed_volume(testing::run(lbs, rig, last.pose), rig.bind_mesh.triangles);
    report("arm twist", 180.0, vd / rest, vl / rest);
    EXPECT_LT(std::abs(vd / rest - 1.0), 0.05);
  }
}

// The largest change of the angle between adjacent faces' normals from rest, over edges
// near the joint (both ends blended): how sharp the crease at the joint is.
double joint_crease(const Rig& rig, std::span<const Vec3> p) {
  const auto& t = rig.bind_mesh.triangles;
  auto normal = [&](std::span<const Vec3> x, const Triangle& f) {
    return (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]).normalized();
  };
  double worst = 0.0;
  for (std::size_t a = 0; a < t.size(); ++a)
    for (std::size_t b = a + 1; b < t.size(); ++b) {
      int shared = 0;
      for (auto i : t[a])
        for (auto j : t[b]) shared += i == j;
      if (shared != 2) continue;
      const auto joint = [&](const Triangle& f) {
        return rig.weights.of(f[0]).size() > 1 || rig.weights.of(f[1]).size() > 1;
      };
      if (!joint(t[a])) continue;
      const double rest = std::acos(std::clamp(
          normal(rig.bind_mesh.positions, t[a]).dot(normal(rig.bind_mesh.positions, t[b])), -1.0,
          1.0));
      const double now = std::acos(std::clamp(normal(p, t[a]).dot(normal(p, t[b])), -1.0, 1.0));
      worst = std::max(worst, std::abs(now - rest));
    }
  return worst;
}

TEST(DirectDeltaMush, JointIsSmootherThanLbs) {
  const Scene scene = make_cylinder_scene({.rings = 32, .segments = 12});
  const Rig& rig = scene.rig;
  const DirectDeltaMush ddm(rig);
  const LinearBlendSkinning lbs(rig);
  const Pose pose = testing::bend(rig, 120.0);
  EXPECT_LT(joint_crease(rig, testing::run(ddm, rig, pose)),
            joint_crease(rig, testing::run(lbs, rig, pose)));
}

TEST(DirectDeltaMush, ObtuseTrianglesStayBounded) {
  // A cylinder whose alternate rings are turned by half a segment and pushed towards the
  // previous ring, so that a quarter of the triangles or more have an angle above 110
  // degrees: cotangent weights would be negative there (libigl's reports of exploding
  // meshes). With uniform, non-negative weights every smoothed moment is a convex combination.
  Scene scene = make_cylinder_scene({.rings = 32, .segments = 12});
  Rig& rig = scene.rig;
  for (std::size_t v = 0; v + 2 < rig.bind_mesh.vertex_count(); ++v) {
    const std::size_t ring = v / 12;
    const double a = 2.0 * M_PI * (static_cast<double>(v % 12) + 0.5 * (ring % 2)) / 12.0;
    rig.bind_mesh.positions[v].y() = 0.5 * std::cos(a);
    rig.bind_mesh.positions[v].z() = 0.5 * std::sin(a);
  }
  // Flatten the rings' spacing at alternate rings so the triangles get very obtuse angles.
  for (std::size_t v = 0; v + 2 < rig.bind_mesh.vertex_count(); ++v)
    if ((v / 12) % 2) rig.bind_mesh.positions[v].x() -= 0.06;
  std::size_t obtuse = 0;
  for (const Triangle& t : rig.bind_mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = rig.bind_mesh.positions[t[(k + 1) % 3]] - rig.bind_mesh.positions[t[k]];
      const Vec3 e2 = rig.bind_mesh.positions[t[(k + 2) % 3]] - rig.bind_mesh.positions[t[k]];
      if (e1.normalized().dot(e2.normalized()) < std::cos(110.0 * M_PI / 180.0)) ++obtuse;
    }
  ASSERT_GT(obtuse, rig.bind_mesh.triangle_count() / 4);
  // Bounded: finite, and inside the box of every bone's rigid image of the mesh grown by one
  // limb radius (the smoothed moments are convex combinations of rest moments, so the fit
  // cannot leave the bones' reach; an indefinite smoothing operator grows without bound).
  for (const DdmParams& params : {DdmParams{}, DdmParams{.iterations = 50, .lambda = 10.0}}) {
    const DirectDeltaMush ddm(rig, params);
    for (const double deg : {60.0, 150.0}) {
      const Pose pose = testing::bend(rig, deg);
      Eigen::AlignedBox3d reach;
      for (const Mat34& s : rig.skeleton.skinning_matrices(pose))
        for (const Vec3& u : rig.bind_mesh.positions) reach.extend(s.leftCols<3>() * u + s.col(3));
      reach.min() -= Vec3::Constant(0.5), reach.max() += Vec3::Constant(0.5);
      for (const Vec3& x : testing::run(ddm, rig, pose)) {
        ASSERT_TRUE(x.allFinite());
        ASSERT_TRUE(reach.contains(x)) << x.transpose() << " at " << deg;
      }
    }
  }
}

TEST(DirectDeltaMush, OneAndTwoThreadsGiveTheSameBits) {
  const Scene scene = make_cylinder_scene({.rings = 64, .segments = 48});
  const Rig& rig = scene.rig;
  const Pose pose = testing::bend(rig, 120.0);
  auto run_with = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const DirectDeltaMush ddm(rig);
    return testing::run(ddm, rig, pose);
  };
  const auto one = run_with(1), two = run_with(2);
  for (std::size_t v = 0; v < one.size(); ++v)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(one[v][k]), std::bit_cast<std::uint64_t>(two[v][k]));
}

TEST(DirectDeltaMush, RejectsBadSettingsByName) {
  const Rig rig = strip_rig();
  auto message = [&](const DdmParams& params) {
    try {
      DirectDeltaMush ddm(rig, params);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({.iterations = 0}).find("iterations"), std::string::npos);
  EXPECT_NE(message({.lambda = -1.0}).find("lambda"), std::string::npos);
  EXPECT_NE(message({.lambda = 1.0, .kappa = 2.0}).find("kappa"), std::string::npos);
  EXPECT_NE(message({.alpha = 1.0}).find("alpha"), std::string::npos);
  EXPECT_NE(message({.omega_threshold = 0.5}).find("omega_threshold"), std::string::npos);
}

}  // namespace
}  // namespace ccm
