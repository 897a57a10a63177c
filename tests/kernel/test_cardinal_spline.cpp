// Cardinal splines (paper section 3.3, eq. 1) and their knot parameterisations.
#include <gtest/gtest.h>

#include <ccm/kernel/cardinal_spline.hpp>
#include <ccm/kernel/knot_parameterization.hpp>
#include <cmath>
#include <vector>

namespace ccm {
namespace {

std::vector<Vec3> wavy_knots() {
  // Uneven spacing on purpose: chord length and uniform then differ.
  return {Vec3(0, 0, 0),      Vec3(1, 0.5, 0), Vec3(1.5, 2, 0.3),
          Vec3(4, 2.2, -0.5), Vec3(4.3, 3, 1), Vec3(6, 3, 1)};
}

TEST(CardinalSpline, InterpolatesItsKnotsUnderEveryParameterisation) {
  const auto knots = wavy_knots();
  for (const double alpha : {0.0, 0.5, 1.0}) {
    const CardinalSpline spline(knots, alpha, -0.5);
    for (std::size_t k = 0; k < knots.size(); ++k)
      EXPECT_LT((spline.position(spline.parameters()[k]) - knots[k]).norm(), 1e-12)
          << "alpha " << alpha << " knot " << k;
  }
}

TEST(CardinalSpline, KnotParametersFollowChordLengthPowers) {
  const auto knots = wavy_knots();
  for (const double alpha : {0.0, 0.5, 1.0}) {
    const auto t = knot_parameters(knots, alpha);
    for (std::size_t k = 1; k < knots.size(); ++k)
      EXPECT_NEAR(t[k] - t[k - 1], std::pow((knots[k] - knots[k - 1]).norm(), alpha), 1e-12);
  }
}

TEST(CardinalSpline, IsC1AtInteriorKnotsWithRespectToT) {
  const auto knots = wavy_knots();
  for (const double alpha : {0.0, 0.5, 1.0}) {
    const CardinalSpline spline(knots, alpha, -0.5);
    for (std::size_t k = 1; k + 1 < knots.size(); ++k) {
      // dC/dt at the end of segment k-1 and at the start of segment k, from the segments.
      const HermiteSegment& before = spline.segment(k - 1);
      const HermiteSegment& after = spline.segment(k);
      const Vec3 left = before.derivative(1.0) / before.span;
      const Vec3 right = after.derivative(0.0) / after.span;
      EXPECT_LT((left - right).norm(), 1e-12 * (1.0 + left.norm())) << "knot " << k;
      EXPECT_LT((left - spline.tangent(k)).norm(), 1e-12 * (1.0 + left.norm()));
      // And the positions meet.
      EXPECT_LT((before.position(1.0) - after.position(0.0)).norm(), 1e-14);
    }
  }
}

TEST(CardinalSpline, FullTensionGivesZeroTangents) {
  const CardinalSpline spline(wavy_knots(), 1.0, 1.0);
  for (std::size_t k = 0; k < spline.knot_count(); ++k) EXPECT_EQ(spline.tangent(k).norm(), 0.0);
  // With zero tangents a segment is the smoothstep blend of its two knots.
  const HermiteSegment& s = spline.segment(2);
  const double h = 3.0 * 0.3 * 0.3 - 2.0 * 0.3 * 0.3 * 0.3;
  EXPECT_LT((s.position(0.3) - ((1.0 - h) * s.start + h * s.end)).norm(), 1e-14);
}

TEST(CardinalSpline, UniformZeroTensionIsCatmullRomMatrixForm) {
  const auto p = wavy_knots();
  const CardinalSpline spline(p, 0.0, 0.0);
  // The classic matrix: C(u) = 1/2 [1 u u^2 u^3] M [P_{k-1} P_k P_{k+1} P_{k+2}]^T.
  Eigen::Matrix4d m;
  m << 0, 2, 0, 0, -1, 0, 1, 0, 2, -5, 4, -1, -1, 3, -3, 1;
  for (std::size_t k = 1; k + 2 < p.size(); ++k)
    for (const double u : {0.0, 0.1, 0.37, 0.5, 0.81, 1.0}) {
      const Eigen::RowVector4d powers(1.0, u, u * u, u * u * u);
      const Eigen::RowVector4d w = 0.5 * powers * m;
      const Vec3 expected = w[0] * p[k - 1] + w[1] * p[k] + w[2] * p[k + 1] + w[3] * p[k + 2];
      EXPECT_LT((spline.segment(k).position(u) - expected).norm(), 1e-12) << k << " " << u;
      EXPECT_LT((spline.position(static_cast<double>(k) + u) - expected).norm(), 1e-12);
    }
}

TEST(CardinalSpline, EvenlySpacedCollinearKnotsStayOnTheLine) {
  const Vec3 origin(1, 2, 3), dir = Vec3(1, -2, 0.5).normalized();
  std::vector<Vec3> knots;
  for (int k = 0; k < 7; ++k) knots.push_back(origin + 0.7 * k * dir);
  for (const double alpha : {0.0, 0.5, 1.0})
    for (const double q : {-1.0, -0.5, 0.0, 0.5}) {
      const CardinalSpline spline(knots, alpha, q);
      for (int i = 0; i <= 600; ++i) {
        const double t = spline.parameters().back() * i / 600.0;
        const Vec3 off = spline.position(t) - origin;
        EXPECT_LT((off - off.dot(dir) * dir).norm(), 1e-12) << "alpha " << alpha << " q " << q;
      }
    }
}

// True when the polyline of 400 samples of the segment crosses itself (in the xy plane).
bool segment_self_intersects(const HermiteSegment& s) {
  constexpr int kSamples = 400;
  std::vector<Eigen::Vector2d> c;
  for (int i = 0; i <= kSamples; ++i) c.push_back(s.position(double(i) / kSamples).head<2>());
  const auto orient = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         const Eigen::Vector2d& p) {
    return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
  };
  for (int i = 0; i < kSamples; ++i)
    for (int j = i + 2; j < kSamples; ++j)
      if (orient(c[i], c[i + 1], c[j]) * orient(c[i], c[i + 1], c[j + 1]) < 0 &&
          orient(c[j], c[j + 1], c[i]) * orient(c[j], c[j + 1], c[i + 1]) < 0)
        return true;
  return false;
}

// The slowest speed |dC/du| along the segment, sampled finely: near zero means a cusp.
double slowest_speed(const HermiteSegment& s) {
  double slowest = s.derivative(0.0).norm();
  for (int i = 1; i <= 2000; ++i) slowest = std::min(slowest, s.derivative(i / 2000.0).norm());
  return slowest;
}

TEST(CardinalSpline, CentripetalHasNoLoopWhereUniformDoes) {
  // Yuksel et al. 2009's situation: a short middle segment between long outer ones that fold
  // back. Uniform Catmull-Rom overshoots into a loop (and nearly stops, a cusp in the
  // making); the centripetal segment stays simple and keeps moving.
  const std::array<Vec3, 4> p{Vec3(-2.5, 2, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(-1.8, -1.1, 0)};
  const HermiteSegment uniform = cardinal_segment(p, knot_alpha::kUniform, 0.0);
  const HermiteSegment centripetal = cardinal_segment(p, knot_alpha::kCentripetal, 0.0);
  EXPECT_TRUE(segment_self_intersects(uniform));
  EXPECT_FALSE(segment_self_intersects(centripetal));
  EXPECT_GT(slowest_speed(centripetal), 5.0 * slowest_speed(uniform));
}

TEST(CardinalSpline, CoincidentKnotsGiveFiniteResults) {
  const std::vector<Vec3> knots{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0),
                                Vec3(2, 1, 0)};
  for (const double alpha : {0.0, 0.5, 1.0}) {
    const CardinalSpline spline(knots, alpha, -0.5);
    EXPECT_EQ(spline.degenerate_intervals(), alpha > 0.0 ? 2u : 0u);
    for (int i = 0; i <= 100; ++i) {
      const double t = spline.parameters().back() * i / 100.0;
      EXPECT_TRUE(spline.position(t).allFinite());
      EXPECT_TRUE(spline.derivative(t).allFinite());
    }
    for (std::size_t k = 0; k < spline.segment_count(); ++k) {
      const double u = nearest_parameter(spline.segment(k), Vec3(1, 0.3, 0));
      EXPECT_TRUE(std::isfinite(u));
      EXPECT_GE(u, 0.0);
      EXPECT_LE(u, 1.0);
    }
  }
  // Two knots only, both the same point: the phantom knots coincide too.
  const CardinalSpline point({Vec3(1, 1, 1), Vec3(1, 1, 1)}, 1.0, -0.5);
  EXPECT_LT((point.position(0.0) - Vec3(1, 1, 1)).norm(), 1e-15);
  EXPECT_TRUE(point.derivative(0.0).allFinite());
}

TEST(CardinalSpline, NearestParameterFindsPointsOnAndOffTheCurve) {
  const CardinalSpline spline(wavy_knots(), 1.0, -0.5);
  const HermiteSegment& s = spline.segment(2);
  for (const double u : {0.0, 0.13, 0.5, 0.77, 1.0})
    EXPECT_NEAR(nearest_parameter(s, s.position(u)), u, 1e-9);
  // A point pushed a little off the curve, perpendicular to it, projects back.
  const double u = 0.42;
  const Vec3 normal = s.derivative(u).cross(Vec3::UnitZ()).normalized();
  EXPECT_NEAR(nearest_parameter(s, s.position(u) + 0.05 * normal), u, 1e-6);
}

TEST(CardinalSpline, NonUniformTangentsAgreeWithEq1OnEvenKnotsAndLeanToTheShortChord) {
  // Evenly spaced (in t) knots: both rules give the same tangents.
  const auto knots = wavy_knots();
  const CardinalSpline paper(knots, 0.0, -0.5, TangentRule::kPaper);
  const CardinalSpline non_uniform(knots, 0.0, -0.5, TangentRule::kNonUniform);
  for (std::size_t k = 0; k < knots.size(); ++k)
    EXPECT_LT((paper.tangent(k) - non_uniform.tangent(k)).norm(), 1e-12) << k;
  // A short chord along +x, then a long one up the diagonal: eq. 1 points across the corner,
  // the non-uniform tangent stays close to the short chord's direction.
  const Vec3 before(0, 0, 0), at(0.2, 0, 0), after(1.2, 1, 0);
  const double t_at = 0.2, t_after = 0.2 + (after - at).norm();
  const Vec3 eq1 = cardinal_tangent(before, after, 0.0, t_after, 0.0);
  const Vec3 nu = non_uniform_tangent(before, at, after, 0.0, t_at, t_after, 0.0);
  EXPECT_GT(nu.normalized().x(), eq1.normalized().x());
  EXPECT_GT(nu.normalized().x(), 0.95);
  // Coincident knots: finite.
  EXPECT_TRUE(non_uniform_tangent(at, at, at, 0.0, 0.0, 0.0, -0.5).allFinite());
  // The non-uniform spline still interpolates and is C1.
  const CardinalSpline chord(knots, 1.0, -0.5, TangentRule::kNonUniform);
  for (std::size_t k = 1; k + 1 < knots.size(); ++k) {
    EXPECT_LT((chord.position(chord.parameters()[k]) - knots[k]).norm(), 1e-12);
    const Vec3 left = chord.segment(k - 1).derivative(1.0) / chord.segment(k - 1).span;
    const Vec3 right = chord.segment(k).derivative(0.0) / chord.segment(k).span;
    EXPECT_LT((left - right).norm(), 1e-12 * (1.0 + left.norm()));
  }
}

TEST(CardinalSpline, TangentRuleNamesRoundTrip) {
  for (const TangentRule r : {TangentRule::kPaper, TangentRule::kNonUniform})
    EXPECT_EQ(tangent_rule_from_string(to_string(r)), r);
  EXPECT_FALSE(tangent_rule_from_string("catmull").has_value());
}

TEST(CardinalSpline, RejectsBadParameters) {
  EXPECT_THROW(CardinalSpline({Vec3::Zero()}, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(CardinalSpline(wavy_knots(), 1.5, 0.0), std::invalid_argument);
  EXPECT_THROW(CardinalSpline(wavy_knots(), 1.0, -1.5), std::invalid_argument);
  EXPECT_THROW(CardinalSpline({Vec3::Zero(), Vec3(NAN, 0, 0)}, 1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace ccm
