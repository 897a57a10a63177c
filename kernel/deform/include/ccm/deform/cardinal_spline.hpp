#pragma once
// Cubic cardinal splines (the paper's section 3.3): Hermite segments whose tangents follow
// eq. 1, m_k = (1 - q) (P_{k+1} - P_{k-1}) / (t_{k+1} - t_{k-1}), on a knot
// parameterisation of exponent alpha (knot_parameterization.hpp). q = 0 with alpha = 0 is
// the uniform Catmull-Rom spline; q = 1 gives zero tangents.
#include <array>
#include <ccm/core/geometry_types.hpp>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace ccm {

// The four cubic Hermite basis functions at local parameter u in [0, 1].
struct HermiteBasis {
  double start = 1.0, start_tangent = 0.0, end = 0.0, end_tangent = 0.0;
  // Inline: CCM evaluates it per free vertex and frame from the stored u.
  static HermiteBasis at(double u) {
    const double u2 = u * u, u3 = u2 * u;
    return {2.0 * u3 - 3.0 * u2 + 1.0, u3 - 2.0 * u2 + u, -2.0 * u3 + 3.0 * u2, u3 - u2};
  }
};

// One segment between P_k and P_{k+1}, its tangents already multiplied by the parameter
// span D = t_{k+1} - t_k, so that C(u) needs no division (D may be zero on degenerate knots).
struct HermiteSegment {
  Vec3 start = Vec3::Zero();
  Vec3 start_tangent = Vec3::Zero();  // D m_k
  Vec3 end = Vec3::Zero();
  Vec3 end_tangent = Vec3::Zero();  // D m_{k+1}
  double span = 0.0;                // D

  Vec3 position(double u) const;
  Vec3 position(const HermiteBasis& b) const {
    return {coordinate(b, start[0], start_tangent[0], end[0], end_tangent[0]),
            coordinate(b, start[1], start_tangent[1], end[1], end_tangent[1]),
            coordinate(b, start[2], start_tangent[2], end[2], end_tangent[2])};
  }
  // One coordinate of position(b) from that coordinate of start, start_tangent, end and
  // end_tangent: the form a loop over many segments stored coordinate by coordinate
  // vectorises (CCM's free vertices), with position()'s operations, so its bits.
  static double coordinate(const HermiteBasis& b, double s, double st, double e, double et) {
    return b.start * s + b.start_tangent * st + b.end * e + b.end_tangent * et;
  }
  Vec3 derivative(double u) const;         // dC/du
  Vec3 second_derivative(double u) const;  // d2C/du2
};

// How a knot's tangent is estimated from its neighbours. Both are scaled by (1 - q) and agree
// on uniformly spaced knots; they differ when a short chord meets a long one.
enum class TangentRule : std::uint8_t {
  // Paper eq. 1: (P_{k+1} - P_{k-1}) / (t_{k+1} - t_{k-1}), the chord across the knot.
  kPaper = 0,
  // The derivative at t_k of the non-uniform Catmull-Rom curve (Barry-Goldman pyramid, as
  // analysed by Yuksel et al. 2009, the paper's ref. 14):
  //   (P_k - P_{k-1})/(t_k - t_{k-1}) - (P_{k+1} - P_{k-1})/(t_{k+1} - t_{k-1})
  //     + (P_{k+1} - P_k)/(t_{k+1} - t_k)
  // It leans towards the shorter chord, so a knot next to a long segment keeps the direction
  // of its own side (a bone) instead of pointing across the joint.
  kNonUniform = 1,
};

const char* to_string(TangentRule rule);
// "paper" or "non_uniform" (the names to_string gives); nullopt for anything else.
std::optional<TangentRule> tangent_rule_from_string(std::string_view name);

// The rule CardinalSpline and CCM (CcmParams::tangent_rule) use unless told otherwise.
inline constexpr TangentRule kDefaultTangentRule = TangentRule::kNonUniform;

// Paper eq. 1. Returns zero (a defined, flat tangent) when t_after == t_before, which only
// happens when both chords around the knot vanish under a non-uniform parameterisation.
// Inline, with knot_interval: CCM builds every chain segment of every frame with them.
inline Vec3 cardinal_tangent(const Vec3& before, const Vec3& after, double t_before, double t_after,
                             double tension) {
  const double dt = t_after - t_before;
  if (!(dt > 0.0)) return Vec3::Zero();
  return ((1.0 - tension) / dt) * (after - before);
}

// The kNonUniform rule; terms whose interval vanishes are dropped, so coincident knots give a
// finite (possibly zero) tangent.
inline Vec3 non_uniform_tangent(const Vec3& before, const Vec3& at, const Vec3& after,
                                double t_before, double t_at, double t_after, double tension) {
  // One division per interval, not per coordinate: this is most of a CCM frame's spline pass.
  const auto inverse = [](double dt) { return dt > 0.0 ? 1.0 / dt : 0.0; };
  const double a = inverse(t_at - t_before), b = inverse(t_after - t_before),
               c = inverse(t_after - t_at);
  return (1.0 - tension) * (a * (at - before) - b * (after - before) + c * (after - at));
}

// m_k of the knot `at` under `rule`, from its neighbours and the parameter intervals
// d_before = t_k - t_{k-1} and d_after = t_{k+1} - t_k. Measured from t_{k-1} = 0 and built
// from the intervals themselves (not from running sums of them), so that every caller gets
// the same bits for the same knots.
inline Vec3 knot_tangent(const Vec3& before, const Vec3& at, const Vec3& after, double d_before,
                         double d_after, double tension, TangentRule rule) {
  if (rule == TangentRule::kNonUniform)
    return non_uniform_tangent(before, at, after, 0.0, d_before, d_before + d_after, tension);
  return cardinal_tangent(before, after, 0.0, d_before + d_after, tension);
}

// The knot a chain lacks beyond its end: 2 P_end - P_neighbour (DESIGN.md section 3).
inline Vec3 phantom_knot(const Vec3& end, const Vec3& neighbour) {
  return 2.0 * end - neighbour;
}

// The four knots the segment from `start` to `end` reads: `before` and `after`, or where one
// is null (the segment ends its chain there) the phantom knot beyond that end.
inline std::array<Vec3, 4> segment_knots(const Vec3* before, const Vec3& start, const Vec3& end,
                                         const Vec3* after) {
  return {before ? *before : phantom_knot(start, end), start, end,
          after ? *after : phantom_knot(end, start)};
}

// The four knots of segment k (from knots[k] to knots[k + 1]) of the open chain `knots`: as
// segment_knots, with the chain's own neighbours where it has them.
inline std::array<Vec3, 4> chain_segment_knots(std::span<const Vec3> knots, std::size_t k) {
  const Vec3 &start = knots[k], &end = knots[k + 1];
  return {k > 0 ? knots[k - 1] : phantom_knot(start, end), start, end,
          k + 2 < knots.size() ? knots[k + 2] : phantom_knot(end, start)};
}

// THE Hermite segment builder: the segment between knots[1] and knots[2], with knots[0] and
// knots[3] as outer knots, its knot intervals taken from these knots (so a chain's t follows
// its current shape). CardinalSpline and CCM (at bind time and in every frame) build every
// segment here, so the tested spline is the one CCM runs.
HermiteSegment cardinal_segment(const std::array<Vec3, 4>& knots, double alpha, double tension,
                                TangentRule rule = kDefaultTangentRule);

// Segment k of the open chain `knots` (phantom knots at both ends): cardinal_segment on
// chain_segment_knots(knots, k).
inline HermiteSegment chain_segment(std::span<const Vec3> knots, std::size_t k, double alpha,
                                    double tension, TangentRule rule = kDefaultTangentRule) {
  return cardinal_segment(chain_segment_knots(knots, k), alpha, tension, rule);
}

// The local parameter u in [0, 1] of the point of `segment` nearest to `point`: the best of a
// coarse sampling, refined by clamped Newton steps on |C(u) - point|^2. Always finite.
double nearest_parameter(const HermiteSegment& segment, const Vec3& point);

// An open cardinal spline through all its knots, with phantom knots at both ends.
class CardinalSpline {
 public:
  // Throws InputError (a chain, its knots and parameters come from a scene) for fewer than
  // two knots, a non-finite knot, alpha outside [0, 1] or tension outside [-1, 1].
  CardinalSpline(std::vector<Vec3> knots, double alpha, double tension,
                 TangentRule rule = kDefaultTangentRule);

  std::size_t knot_count() const { return knots_.size(); }
  std::size_t segment_count() const { return segments_.size(); }
  const std::vector<Vec3>& knots() const { return knots_; }
  const std::vector<double>& parameters() const { return parameters_; }  // t_k
  const HermiteSegment& segment(std::size_t k) const { return segments_[k]; }
  const Vec3& tangent(std::size_t k) const { return tangents_[k]; }  // m_k
  // Knot intervals of zero parameter length (coincident knots under alpha > 0).
  std::size_t degenerate_intervals() const { return degenerate_intervals_; }

  // C(t) and dC/dt for t in [t_0, t_last] (clamped outside). On a zero-span segment the
  // position is its knot and the derivative the knot's tangent.
  Vec3 position(double t) const;
  Vec3 derivative(double t) const;

 private:
  // The segment containing t and the local parameter in it.
  std::size_t locate(double t, double& u) const;

  std::vector<Vec3> knots_;
  std::vector<double> parameters_;
  std::vector<Vec3> tangents_;
  std::vector<HermiteSegment> segments_;
  std::size_t degenerate_intervals_ = 0;
};

}  // namespace ccm
