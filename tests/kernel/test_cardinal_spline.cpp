// Cardinal splines (paper section 3.3, eq. 1) and their knot parameterisations.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <ccm/core/errors.hpp>
#include <ccm/deform/cardinal_spline.hpp>
#include <ccm/deform/ccm.hpp>
#include <ccm/deform/knot_parameterization.hpp>
#include <cmath>
#include <cstdint>
#include <span>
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
    const CardinalSpline spline(knots, alpha, -0.5, TangentRule::kPaper);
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
    const CardinalSpline spline(knots, alpha, -0.5, TangentRule::kPaper);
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
  const CardinalSpline spline(wavy_knots(), 1.0, 1.0, TangentRule::kPaper);
  for (std::size_t k = 0; k < spline.knot_count(); ++k) EXPECT_EQ(spline.tangent(k).norm(), 0.0);
  // With zero tangents a segment is the smoothstep blend of its two knots.
  const HermiteSegment& s = spline.segment(2);
  const double h = 3.0 * 0.3 * 0.3 - 2.0 * 0.3 * 0.3 * 0.3;
  EXPECT_LT((s.position(0.3) - ((1.0 - h) * s.start + h * s.end)).norm(), 1e-14);
}

TEST(CardinalSpline, UniformZeroTensionIsCatmullRomMatrixForm) {
  const auto p = wavy_knots();
  const CardinalSpline spline(p, 0.0, 0.0, TangentRule::kPaper);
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
      const CardinalSpline spline(knots, alpha, q, TangentRule::kPaper);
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
  const HermiteSegment uniform =
      cardinal_segment(p, knot_alpha::kUniform, 0.0, TangentRule::kPaper);
  const HermiteSegment centripetal =
      cardinal_segment(p, knot_alpha::kCentripetal, 0.0, TangentRule::kPaper);
  EXPECT_TRUE(segment_self_intersects(uniform));
  EXPECT_FALSE(segment_self_intersects(centripetal));
  EXPECT_GT(slowest_speed(centripetal), 5.0 * slowest_speed(uniform));
}

TEST(CardinalSpline, CoincidentKnotsGiveFiniteResults) {
  const std::vector<Vec3> knots{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0),
                                Vec3(2, 1, 0)};
  for (const double alpha : {0.0, 0.5, 1.0}) {
    const CardinalSpline spline(knots, alpha, -0.5, TangentRule::kPaper);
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
  const CardinalSpline point({Vec3(1, 1, 1), Vec3(1, 1, 1)}, 1.0, -0.5, TangentRule::kPaper);
  EXPECT_LT((point.position(0.0) - Vec3(1, 1, 1)).norm(), 1e-15);
  EXPECT_TRUE(point.derivative(0.0).allFinite());
}

TEST(CardinalSpline, NearestParameterFindsPointsOnAndOffTheCurve) {
  const CardinalSpline spline(wavy_knots(), 1.0, -0.5, TangentRule::kPaper);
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
  EXPECT_THROW(CardinalSpline({Vec3::Zero()}, 1.0, 0.0), InputError);
  EXPECT_THROW(CardinalSpline(wavy_knots(), 1.5, 0.0), InputError);
  EXPECT_THROW(CardinalSpline(wavy_knots(), 1.0, -1.5), InputError);
  EXPECT_THROW(CardinalSpline({Vec3::Zero(), Vec3(NAN, 0, 0)}, 1.0, 0.0), InputError);
}

constexpr TangentRule kRules[] = {TangentRule::kPaper, TangentRule::kNonUniform};

bool same_bits(const Vec3& a, const Vec3& b) {
  for (int k = 0; k < 3; ++k)
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
  return true;
}

bool same_bits(const HermiteSegment& a, const HermiteSegment& b) {
  return same_bits(a.start, b.start) && same_bits(a.start_tangent, b.start_tangent) &&
         same_bits(a.end, b.end) && same_bits(a.end_tangent, b.end_tangent) &&
         std::bit_cast<std::uint64_t>(a.span) == std::bit_cast<std::uint64_t>(b.span);
}

TEST(CardinalSegment, InterpolatesItsInnerKnotsAtItsEndsForEveryRuleAndAlpha) {
  const auto w = wavy_knots();
  const std::vector<std::array<Vec3, 4>> quads = {
      {w[0], w[1], w[2], w[3]},
      {w[2], w[3], w[4], w[5]},
      // A short chord between long ones, and an outer knot on an inner one.
      {Vec3(-2.5, 2, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(-1.8, -1.1, 0)},
      {w[1], w[1], w[2], w[3]}};
  for (const TangentRule rule : kRules)
    for (const double alpha : {0.0, 0.25, 0.5, 1.0})
      for (const double q : {-1.0, -0.5, 0.0, 0.5, 1.0})
        for (const auto& p : quads) {
          const HermiteSegment s = cardinal_segment(p, alpha, q, rule);
          EXPECT_LT((s.position(0.0) - p[1]).norm(), 1e-15) << to_string(rule) << " " << alpha;
          EXPECT_LT((s.position(1.0) - p[2]).norm(), 1e-14) << to_string(rule) << " " << alpha;
          // Its end derivatives are the knots' tangents times the span.
          const double d0 = knot_interval(p[0], p[1], alpha), d1 = knot_interval(p[1], p[2], alpha),
                       d2 = knot_interval(p[2], p[3], alpha);
          EXPECT_EQ(s.span, d1);
          EXPECT_LT(
              (s.derivative(0.0) - d1 * knot_tangent(p[0], p[1], p[2], d0, d1, q, rule)).norm(),
              1e-12);
          EXPECT_LT(
              (s.derivative(1.0) - d1 * knot_tangent(p[1], p[2], p[3], d1, d2, q, rule)).norm(),
              1e-12);
        }
}

TEST(CardinalSegment, ChainEndsReadPhantomKnots) {
  const auto w = wavy_knots();
  const std::span<const Vec3> chain(w);
  const auto first = chain_segment_knots(chain, 0);
  EXPECT_TRUE(same_bits(first[0], phantom_knot(w[0], w[1])));
  EXPECT_TRUE(same_bits(first[3], w[2]));
  const auto last = chain_segment_knots(chain, w.size() - 2);
  EXPECT_TRUE(same_bits(last[0], w[w.size() - 3]));
  EXPECT_TRUE(same_bits(last[3], phantom_knot(w.back(), w[w.size() - 2])));
  // Two knots: both outer knots are phantoms.
  const auto only = chain_segment_knots(chain.first(2), 0);
  EXPECT_TRUE(same_bits(only[0], phantom_knot(w[0], w[1])));
  EXPECT_TRUE(same_bits(only[3], phantom_knot(w[1], w[0])));
}

TEST(CardinalSegment, TheClassIsBuiltFromChainSegmentsToTheBit) {
  const auto knots = wavy_knots();
  for (const TangentRule rule : kRules)
    for (const double alpha : {0.0, 0.5, 1.0}) {
      const CardinalSpline spline(knots, alpha, -0.5, rule);
      for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
        const HermiteSegment s = chain_segment(knots, k, alpha, -0.5, rule);
        EXPECT_TRUE(same_bits(spline.segment(k), s)) << to_string(rule) << " " << alpha << " " << k;
        EXPECT_TRUE(
            same_bits(s, cardinal_segment(chain_segment_knots(knots, k), alpha, -0.5, rule)));
        // Positions along the class's parameter t are the function's at the local u.
        for (const double u : {0.25, 0.5, 0.75}) {  // inside: t_k itself ends segment k - 1
          const double t = spline.parameters()[k] + u * s.span;
          const double local = (t - spline.parameters()[k]) / s.span;
          EXPECT_TRUE(same_bits(spline.position(t), s.position(local))) << k << " " << u;
        }
        // The class's knot tangents are the ones its segments were scaled from.
        EXPECT_LT((spline.tangent(k) * s.span - s.start_tangent).norm(), 1e-12);
        EXPECT_LT((spline.tangent(k + 1) * s.span - s.end_tangent).norm(), 1e-12);
      }
    }
}

TEST(CardinalSegment, TheClassDefaultsToCcmsTangentRule) {
  EXPECT_EQ(CcmParams{}.tangent_rule, kDefaultTangentRule);
  EXPECT_EQ(kDefaultTangentRule, TangentRule::kNonUniform);
  // Uneven chord-length knots, where the rules differ.
  const auto knots = wavy_knots();
  const CardinalSpline by_default(knots, 1.0, -0.5);
  const CardinalSpline non_uniform(knots, 1.0, -0.5, TangentRule::kNonUniform);
  const CardinalSpline paper(knots, 1.0, -0.5, TangentRule::kPaper);
  bool differs_from_paper = false;
  for (std::size_t k = 0; k < by_default.segment_count(); ++k) {
    EXPECT_TRUE(same_bits(by_default.segment(k), non_uniform.segment(k))) << k;
    differs_from_paper = differs_from_paper || !same_bits(by_default.segment(k), paper.segment(k));
  }
  EXPECT_TRUE(differs_from_paper);
}

}  // namespace
}  // namespace ccm
