// Pose Space Deformation (Lewis et al. 2000) as DESIGN.md section 3 defines it.
//
// The real samples are ARAP reference shapes made in validators/ (CGAL), which kernel tests
// cannot link. As a deterministic stand-in, every sample here is the DQS deformation of the
// cylinder at the sample pose: it differs from LBS exactly in the blend zone, which is what
// PSD has to learn.
#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/deform/pose_space.hpp>
#include <ccm/deform/psd.hpp>
#include <ccm/deform/rbf_interpolator.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cmath>

#include "rig_fixtures.hpp"

namespace ccm {
namespace {

using testing::bend;
using testing::run;

ShapeSample dqs_sample(const Rig& rig, double deg) {
  const DualQuaternionSkinning dqs(rig);
  return {bend(rig, deg), run(dqs, rig, bend(rig, deg))};
}

double max_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

CylinderParams small_cylinder() {
  CylinderParams p;
  p.rings = 24;
  p.segments = 16;
  return p;
}

class PsdOnCylinder : public ::testing::Test {
 protected:
  Scene scene = make_cylinder_scene(small_cylinder());
  const Rig& rig = scene.rig;
  std::vector<ShapeSample> samples{dqs_sample(rig, 45), dqs_sample(rig, 90), dqs_sample(rig, 135)};
};

TEST_F(PsdOnCylinder, ReproducesEverySampleAtItsPose) {
  const PoseSpaceDeformation psd(rig, samples);
  EXPECT_EQ(psd.sample_count(), 3u);
  for (const ShapeSample& s : samples)
    EXPECT_LT(max_distance(run(psd, rig, s.pose), s.positions), 1e-6);
}

TEST_F(PsdOnCylinder, ReproducesTheBindMeshAtRest) {
  const PoseSpaceDeformation psd(rig, samples);
  EXPECT_LT(max_distance(run(psd, rig, Pose::identity(2)), rig.bind_mesh.positions), 1e-12);
}

TEST_F(PsdOnCylinder, SampleVerticesAreTheDisplacedOnes) {
  // DQS and LBS agree on rigidly bound vertices, so the displaced ones are the blend zone.
  std::size_t blended = 0;
  for (std::size_t v = 0; v < rig.bind_mesh.vertex_count(); ++v)
    if (rig.weights.of(v).size() > 1) ++blended;
  const PoseSpaceDeformation psd(rig, samples);
  EXPECT_GT(blended, 0u);
  EXPECT_EQ(psd.sample_vertices(), blended);
}

TEST_F(PsdOnCylinder, VariesSmoothlyBetweenSamples) {
  // Second differences over a 1-degree sweep stay of the order of a smooth deformer's
  // (DQS): no jumps, no kinks at or between the samples.
  const PoseSpaceDeformation psd(rig, samples);
  const DualQuaternionSkinning dqs(rig);
  const auto second_difference = [&](const Deformer& d) {
    double worst = 0.0;
    std::vector<Vec3> a = run(d, rig, bend(rig, 0)), b = run(d, rig, bend(rig, 1));
    for (int deg = 2; deg <= 150; ++deg) {
      const std::vector<Vec3> c = run(d, rig, bend(rig, deg));
      for (std::size_t v = 0; v < c.size(); ++v)
        worst = std::max(worst, (a[v] - 2.0 * b[v] + c[v]).norm());
      a = std::move(b);
      b = c;
    }
    return worst;
  };
  const double psd_worst = second_difference(psd);
  const double dqs_worst = second_difference(dqs);
  EXPECT_GT(psd_worst, 0.0);
  EXPECT_LT(psd_worst, 4.0 * dqs_worst);
  // Between samples the shape follows the samples' deformer far better than LBS does.
  const LinearBlendSkinning lbs(rig);
  const std::vector<Vec3> truth = dqs_sample(rig, 67.5).positions;
  EXPECT_LT(max_distance(run(psd, rig, bend(rig, 67.5)), truth),
            0.5 * max_distance(run(lbs, rig, bend(rig, 67.5)), truth));
}

TEST_F(PsdOnCylinder, NoSamplesIsLbs) {
  const PoseSpaceDeformation psd(rig, {});
  const LinearBlendSkinning lbs(rig);
  EXPECT_EQ(psd.sample_vertices(), 0u);
  EXPECT_LT(max_distance(run(psd, rig, bend(rig, 70)), run(lbs, rig, bend(rig, 70))), 1e-12);
}

TEST_F(PsdOnCylinder, RejectsBadSamplesNamingThem) {
  auto short_sample = samples;
  short_sample[1].positions.pop_back();
  try {
    const PoseSpaceDeformation psd(rig, short_sample);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 1"), std::string::npos) << e.what();
  }
  auto nan_sample = samples;
  nan_sample[2].positions[5].x() = NAN;
  EXPECT_THROW(PoseSpaceDeformation(rig, nan_sample), InputError);
  auto twice = samples;
  twice.push_back(samples[0]);
  EXPECT_THROW(PoseSpaceDeformation(rig, twice), InputError);
  EXPECT_THROW(PoseSpaceDeformation(rig, {dqs_sample(rig, 0)}), InputError);
  EXPECT_THROW(PoseSpaceDeformation(rig, samples, PsdParams{0.0}), InputError);
  std::vector<Vec3> out(3);
  const PoseSpaceDeformation psd(rig, samples);
  EXPECT_THROW(psd.deform(Pose::identity(2), out), InputError);
}

TEST(GaussianRbf, WeightsAreCardinalAtTheCentresAndSmoothBetween) {
  Eigen::MatrixXd centres(2, 4);
  centres << 0.0, 1.0, 0.0, 1.5, 0.0, 0.0, 1.0, 1.2;
  const GaussianRbfInterpolator rbf(centres, 0.8);
  for (Eigen::Index k = 0; k < centres.cols(); ++k) {
    const Eigen::VectorXd r = rbf.weights(centres.col(k));
    for (Eigen::Index j = 0; j < r.size(); ++j) EXPECT_NEAR(r[j], j == k ? 1.0 : 0.0, 1e-12);
  }
  const Eigen::Vector2d x(0.5, 0.4), dx(1e-4, -2e-4);
  EXPECT_LT((rbf.weights(x + dx) - rbf.weights(x)).norm(), 1e-2);
  EXPECT_THROW(GaussianRbfInterpolator(centres, 0.0), InputError);
  Eigen::MatrixXd twice(2, 2);
  twice << 1.0, 1.0, 2.0, 2.0;
  EXPECT_THROW(GaussianRbfInterpolator(twice, 1.0), InputError);
}

TEST(PoseSpace, UsesRotationVectorsOfNonRootBonesOnly) {
  const Scene scene = make_cylinder_scene(small_cylinder());
  const Rig& rig = scene.rig;
  const std::vector<std::uint32_t> all{
      0, static_cast<std::uint32_t>(rig.bind_mesh.vertex_count() - 1)};
  const PoseSpace space = PoseSpace::for_vertices(rig, all);
  ASSERT_EQ(space.bones(), std::vector<int>{1});  // bone 0 is the root
  Pose pose = Pose::identity(2);
  const Vec3 axis = Vec3(1, 2, -1).normalized();
  pose.local[1] = Affine(Eigen::AngleAxisd(0.7, axis));
  pose.local[0] = Affine(Eigen::AngleAxisd(1.3, Vec3::UnitY()));  // ignored: the root
  const Eigen::VectorXd x = space.coordinates(pose);
  ASSERT_EQ(x.size(), 3);
  EXPECT_LT((Vec3(x) - 0.7 * axis).norm(), 1e-12);
}

}  // namespace
}  // namespace ccm
