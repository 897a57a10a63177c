#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/deform/cardinal_spline.hpp>
#include <ccm/deform/knot_parameterization.hpp>
#include <cmath>

namespace ccm {

Vec3 HermiteSegment::position(double u) const {
  return position(HermiteBasis::at(u));
}

Vec3 HermiteSegment::derivative(double u) const {
  const double u2 = u * u;
  return (6.0 * u2 - 6.0 * u) * start + (3.0 * u2 - 4.0 * u + 1.0) * start_tangent +
         (-6.0 * u2 + 6.0 * u) * end + (3.0 * u2 - 2.0 * u) * end_tangent;
}

Vec3 HermiteSegment::second_derivative(double u) const {
  return (12.0 * u - 6.0) * start + (6.0 * u - 4.0) * start_tangent + (-12.0 * u + 6.0) * end +
         (6.0 * u - 2.0) * end_tangent;
}

const char* to_string(TangentRule rule) {
  switch (rule) {
    case TangentRule::kPaper:
      return "paper";
    case TangentRule::kNonUniform:
      return "non_uniform";
  }
  return "unknown";
}

std::optional<TangentRule> tangent_rule_from_string(std::string_view name) {
  for (const TangentRule r : {TangentRule::kPaper, TangentRule::kNonUniform})
    if (name == to_string(r)) return r;
  return std::nullopt;
}

HermiteSegment cardinal_segment(const std::array<Vec3, 4>& p, double alpha, double tension,
                                TangentRule rule) {
  const double d0 = knot_interval(p[0], p[1], alpha);
  const double d1 = knot_interval(p[1], p[2], alpha);
  const double d2 = knot_interval(p[2], p[3], alpha);
  HermiteSegment s;
  s.span = d1;
  s.start = p[1];
  s.end = p[2];
  s.start_tangent = s.span * knot_tangent(p[0], p[1], p[2], d0, d1, tension, rule);
  s.end_tangent = s.span * knot_tangent(p[1], p[2], p[3], d1, d2, tension, rule);
  return s;
}

double nearest_parameter(const HermiteSegment& segment, const Vec3& point) {
  // Coarse sampling first: a cubic can have two local minima of the distance, and Newton
  // from a bad start would find the wrong one.
  constexpr int kSamples = 16;
  double best_u = 0.0;
  double best_d2 = (segment.position(0.0) - point).squaredNorm();
  for (int i = 1; i <= kSamples; ++i) {
    const double u = static_cast<double>(i) / kSamples;
    const double d2 = (segment.position(u) - point).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best_u = u;
  }
  double u = best_u;
  for (int step = 0; step < 8; ++step) {
    const Vec3 r = segment.position(u) - point;
    const Vec3 d1 = segment.derivative(u);
    const double gradient = d1.dot(r);
    const double curvature = d1.squaredNorm() + segment.second_derivative(u).dot(r);
    // Zero-span or flat segments have no useful second derivative: keep the sampled best.
    if (!(curvature > 1e-300)) break;
    const double next = std::clamp(u - gradient / curvature, 0.0, 1.0);
    if ((segment.position(next) - point).squaredNorm() > r.squaredNorm()) break;
    if (std::abs(next - u) < 1e-15) {
      u = next;
      break;
    }
    u = next;
  }
  return u;
}

CardinalSpline::CardinalSpline(std::vector<Vec3> knots, double alpha, double tension,
                               TangentRule rule)
    : knots_(std::move(knots)) {
  if (knots_.size() < 2)
    throw InputError(fmt::format("cardinal spline: needs at least 2 knots, got {}", knots_.size()));
  if (!(alpha >= 0.0 && alpha <= 1.0))
    throw InputError(fmt::format("cardinal spline: alpha {} outside [0, 1]", alpha));
  if (!(tension >= -1.0 && tension <= 1.0))
    throw InputError(fmt::format("cardinal spline: tension {} outside [-1, 1]", tension));
  for (std::size_t k = 0; k < knots_.size(); ++k)
    if (!knots_[k].allFinite())
      throw InputError(fmt::format("cardinal spline: knot {} is not finite", k));

  const std::size_t n = knots_.size();
  parameters_ = knot_parameters(knots_, alpha);
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (parameters_[k + 1] == parameters_[k]) ++degenerate_intervals_;

  segments_.resize(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k)
    segments_[k] = chain_segment(knots_, k, alpha, tension, rule);
  // The knots' own tangents by the rule the segments use (a phantom knot beyond each end).
  tangents_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 before = k > 0 ? knots_[k - 1] : phantom_knot(knots_[0], knots_[1]);
    const Vec3 after = k + 1 < n ? knots_[k + 1] : phantom_knot(knots_[n - 1], knots_[n - 2]);
    tangents_[k] = knot_tangent(before, knots_[k], after, knot_interval(before, knots_[k], alpha),
                                knot_interval(knots_[k], after, alpha), tension, rule);
  }
}

std::size_t CardinalSpline::locate(double t, double& u) const {
  const std::size_t last = segments_.size() - 1;
  t = std::clamp(t, parameters_.front(), parameters_.back());
  // The first segment whose end parameter reaches t (zero-span segments are passed over).
  const auto it = std::lower_bound(parameters_.begin() + 1, parameters_.end() - 1, t);
  std::size_t k = std::min(static_cast<std::size_t>(it - parameters_.begin()) - 1, last);
  while (k < last && segments_[k].span == 0.0) ++k;
  const double span = segments_[k].span;
  u = span > 0.0 ? std::clamp((t - parameters_[k]) / span, 0.0, 1.0) : 0.0;
  return k;
}

Vec3 CardinalSpline::position(double t) const {
  double u = 0.0;
  const std::size_t k = locate(t, u);
  return segments_[k].position(u);
}

Vec3 CardinalSpline::derivative(double t) const {
  double u = 0.0;
  const std::size_t k = locate(t, u);
  const double span = segments_[k].span;
  if (!(span > 0.0)) return tangents_[k];
  return segments_[k].derivative(u) / span;
}

}  // namespace ccm
